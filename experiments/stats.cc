#include "experiments/stats.h"

#include <cmath>

namespace cipg {

double student_t_975(int dof) {
  // Exact table for small dof (standard values), Cornish-Fisher expansion beyond it
  // (error below 1e-5 for dof > 30).
  static const double table[] = {12.7062, 4.30265, 3.18245, 2.77645, 2.57058, 2.44691, 2.36462, 2.30600,
                                 2.26216, 2.22814, 2.20099, 2.17881, 2.16037, 2.14479, 2.13145, 2.11991,
                                 2.10982, 2.10092, 2.09302, 2.08596, 2.07961, 2.07387, 2.06866, 2.06390,
                                 2.05954, 2.05553, 2.05183, 2.04841, 2.04523, 2.04227};
  if (dof < 1) return 0;
  if (dof <= 30) return table[dof - 1];
  const double z = 1.959963984540054, nu = dof;
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * nu) + (5 * z5 + 16 * z3 + 3 * z) / (96 * nu * nu) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * nu * nu * nu);
}

MeanInterval mean_interval(const std::vector<double>& x) {
  MeanInterval r;
  double sum = 0;
  for (double v : x)
    if (std::isfinite(v)) {
      sum += v;
      ++r.n;
    }
  if (r.n == 0) {
    r.mean = r.low = r.high = std::nan("");
    return r;
  }
  r.mean = sum / r.n;
  r.low = r.high = r.mean;
  if (r.n < 2) return r;
  double ss = 0;
  for (double v : x)
    if (std::isfinite(v)) ss += (v - r.mean) * (v - r.mean);
  const double half = student_t_975(r.n - 1) * std::sqrt(ss / (r.n - 1) / r.n);
  r.low = r.mean - half;
  r.high = r.mean + half;
  return r;
}

}  // namespace cipg
