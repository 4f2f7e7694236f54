#pragma once
// Summary statistics over independent runs, after Agarwal et al., "Deep Reinforcement Learning at
// the Edge of the Statistical Precipice" (NeurIPS 2021, rliable); docs/statistics.md.
//
// Every interval is a two-sided 95% percentile bootstrap interval from kBootstrapResamples = 2000
// resamples of the runs (with replacement), the 2.5% and 97.5% quantiles of the resampled
// statistic interpolated linearly (numpy's default percentile). The resamples come from pcg32
// seeded with the fixed kBootstrapSeed at every call (stream 0; the second sample of
// improvement_interval on stream 1) and the values are sorted first, so an interval depends on its
// values only: the same runs give the same bits in any order, on any thread, in any call order.
// Non-finite values (NaN: a metric that does not apply) are skipped everywhere.

#include <cstdint>
#include <vector>

namespace cipg {

/// Resamples per bootstrap interval.
inline constexpr int kBootstrapResamples = 2000;
/// Seed of the bootstrap generator, the same at every call.
inline constexpr std::uint64_t kBootstrapSeed = 0x5eed'b007'57a7'0001ULL;

/// A point estimate over n runs with its 95% percentile bootstrap interval.
struct MeanInterval {
  int n = 0;        ///< finite values used (improvement_interval: the smaller of the two counts)
  double mean = 0;  ///< the point estimate (the mean for mean_interval); NaN when n = 0
  double low = 0;   ///< 2.5% bootstrap quantile; inside [min, max] of the data; equals mean when n < 2 or all values are equal
  double high = 0;  ///< 97.5% bootstrap quantile; inside [min, max] of the data
};

/// Mean of the finite values of `x` (NaN if none), without an interval.
double finite_mean(const std::vector<double>& x);

/// Mean and 95% percentile bootstrap interval of the mean of the finite values of `x`.
MeanInterval mean_interval(const std::vector<double>& x);

/// Interquartile mean: 2 * integral over u in [0.25, 0.75] of the empirical quantile function, i.e.
/// the mean of the middle 50% of the sorted values with the two boundary values weighted by the
/// fraction of them inside; equals rliable's 25%-trimmed mean when n is a multiple of 4.
double interquartile_mean(const std::vector<double>& x);

/// Interquartile mean of the finite values of `x` and its 95% percentile bootstrap interval.
MeanInterval iqm_interval(const std::vector<double>& x);

/// P(X > Y) = 1/(n m) sum_i sum_j [1(x_i > y_j) + 1/2 1(x_i = y_j)] over the finite values; NaN if either is empty.
double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y);

/// P(X > Y) with a 95% stratified bootstrap interval (the runs of x and of y resampled independently).
MeanInterval improvement_interval(const std::vector<double>& x, const std::vector<double>& y);

/// Which side of a threshold a performance profile counts.
enum class ProfileSide {
  kAbove,  ///< score > tau (higher is better: success rate)
  kBelow,  ///< score < tau (lower is better: steps to the goal)
};

/// Performance profile: for each threshold tau, the fraction of runs whose score is on `side` of tau,
/// with pointwise 95% percentile bootstrap intervals (the same resamples for every tau).
std::vector<MeanInterval> performance_profile(const std::vector<double>& scores, const std::vector<double>& thresholds,
                                              ProfileSide side = ProfileSide::kAbove);

}  // namespace cipg
