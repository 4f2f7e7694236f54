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

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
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

// --- intervals that decide verdicts (docs/statistics.md: coverage measured at 5, 10 and 20 runs) ---

/// The values a statistic can take; an interval is clamped to them.
struct Bounds {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
};

/// Mean of the finite values of `x` with its 95% studentized (bootstrap-t) interval, clamped to
/// `bounds`: with se = s / sqrt(n) (s the standard deviation with divisor n - 1) and, over
/// kBootstrapResamples resamples of the runs, t*_b = (mean*_b - mean) / (s*_b / sqrt(n)), the
/// interval is [mean - t*_(97.5%) se, mean - t*_(2.5%) se] (quantiles interpolated as numpy's
/// default). A resample of one repeated value (s*_b = 0) is studentized by se instead. One value, or
/// all values equal: the point. Same seed rule as mean_interval: the interval depends on the values
/// only.
MeanInterval studentized_mean_interval(const std::vector<double>& x, Bounds bounds = {});

/// x_i - y_i for every index i < min(|x|, |y|) where both are finite: the differences of runs that
/// share a seed (run i of two experiments on the same task and master seed).
std::vector<double> paired_differences(const std::vector<double>& x, const std::vector<double>& y);

/// Mean of the paired differences x_i - y_i with its studentized interval (a paired bootstrap: the
/// pairs are resampled together), clamped to `bounds`; n = the number of pairs.
MeanInterval paired_difference_interval(const std::vector<double>& x, const std::vector<double>& y,
                                        Bounds bounds = {});

/// Probability of improvement on paired runs: (1/n) sum_i [1(x_i > y_i) + 1/2 1(x_i = y_i)] over the
/// n pairs (as paired_differences) with the 95% Wilson score interval of a proportion k / n, k the
/// sum (ties count half): (k + z^2/2) / (n + z^2) -+ z sqrt(k (n - k) / n + z^2 / 4) / (n + z^2),
/// z = 1.959964. NaN without pairs.
MeanInterval paired_improvement_interval(const std::vector<double>& x, const std::vector<double>& y);

/// A 95% percentile bootstrap interval of any statistic of n runs: `statistic(w)` is called once with
/// every weight 1 (the point) and once per resample with w[i] = how often the resample draws run i
/// (the weights sum to n; mean_interval's resamples and seed). A non-finite resampled value counts
/// as +infinity, so the interval can reach it.
MeanInterval percentile_bootstrap(size_t n, const std::function<double(const std::vector<double>& weights)>& statistic);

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
