#pragma once
// Summary statistics over independent runs.

#include <vector>

namespace cipg {

/// Mean and two-sided 95% Student-t confidence interval of a sample.
struct MeanInterval {
  int n = 0;
  double mean = 0;
  double low = 0;   ///< mean - t_{0.975, n-1} s / sqrt(n); equals mean when n < 2
  double high = 0;  ///< mean + t_{0.975, n-1} s / sqrt(n)
};

/// The 0.975 quantile of Student's t with `dof` degrees of freedom (dof >= 1).
double student_t_975(int dof);

/// Mean and 95% interval of the finite values of `x` (NaNs are skipped).
MeanInterval mean_interval(const std::vector<double>& x);

}  // namespace cipg
