#include "experiments/stats.h"

#include <algorithm>
#include <cmath>

#include <pcg_random.hpp>

namespace cipg {

namespace {

constexpr double kLowQuantile = 0.025, kHighQuantile = 0.975;

// An unbiased uniform index in [0, n) (Lemire's multiply-shift with rejection).
std::uint32_t draw_index(pcg32& rng, std::uint32_t n) {
  std::uint64_t m = static_cast<std::uint64_t>(rng()) * n;
  if (static_cast<std::uint32_t>(m) < n) {
    const std::uint32_t threshold = (0u - n) % n;
    while (static_cast<std::uint32_t>(m) < threshold) m = static_cast<std::uint64_t>(rng()) * n;
  }
  return static_cast<std::uint32_t>(m >> 32);
}

// Buffers reused by every call on a thread, so a summary table allocates only when it grows.
struct Scratch {
  std::vector<double> values, other, stats;
  std::vector<std::uint32_t> counts, other_counts, prefix, split_low, split_high;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

void copy_finite(const std::vector<double>& x, std::vector<double>& out) {
  out.clear();
  for (double v : x)
    if (std::isfinite(v)) out.push_back(v);
}

// The order statistic at fractional position h (0-based, linear interpolation) of s, given that
// s[begin, end) holds the largest elements of s and h >= begin; reorders that range.
double order_statistic(std::vector<double>& s, size_t begin, double h) {
  const size_t k = static_cast<size_t>(std::floor(h));
  const auto at = [&](size_t i) { return s.begin() + static_cast<std::ptrdiff_t>(i); };
  std::nth_element(at(begin), at(k), s.end());
  const double a = s[k], frac = h - static_cast<double>(k);
  if (frac == 0 || k + 1 >= s.size()) return a;
  return a + frac * (*std::min_element(at(k + 1), s.end()) - a);
}

// Fills low/high of `r` with the percentile interval of the resampled statistics s, inside [lo, hi].
void set_percentile_interval(MeanInterval& r, std::vector<double>& s, double lo, double hi) {
  const double last = static_cast<double>(s.size() - 1);
  const double h_low = last * kLowQuantile, h_high = last * kHighQuantile;
  r.low = std::clamp(order_statistic(s, 0, h_low), lo, hi);
  // after the first selection every element past floor(h_low) is at least s[floor(h_low)]
  r.high = std::clamp(order_statistic(s, static_cast<size_t>(std::floor(h_low)) + 1, h_high), lo, hi);
}

// The interquartile mean of sorted values taken counts[i] times each (sum of counts = n).
double iqm_of_counts(const std::vector<double>& sorted, const std::vector<std::uint32_t>& counts, size_t n) {
  const double nd = static_cast<double>(n), from = 0.25 * nd, to = 0.75 * nd;
  double sum = 0, pos = 0;
  for (size_t i = 0; i < sorted.size() && pos < to; ++i) {
    const double next = pos + counts[i];
    const double overlap = std::min(next, to) - std::max(pos, from);
    if (overlap > 0) sum += overlap * sorted[i];
    pos = next;
  }
  return std::clamp(sum / (to - from), sorted.front(), sorted.back());
}

}  // namespace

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

double finite_mean(const std::vector<double>& x) {
  double sum = 0;
  int n = 0;
  for (double v : x)
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  return n == 0 ? std::nan("") : sum / n;
}

MeanInterval mean_interval(const std::vector<double>& x) {
  Scratch& w = scratch();
  copy_finite(x, w.values);
  MeanInterval r;
  r.n = static_cast<int>(w.values.size());
  if (r.n == 0) {
    r.mean = r.low = r.high = std::nan("");
    return r;
  }
  const auto [min_it, max_it] = std::minmax_element(w.values.begin(), w.values.end());
  const double lo = *min_it, hi = *max_it;
  if (lo == hi) {
    r.mean = r.low = r.high = lo;
    return r;
  }
  double sum = 0;
  for (double v : w.values) sum += v;
  const double nd = static_cast<double>(r.n);
  r.mean = std::clamp(sum / nd, lo, hi);
  pcg32 rng(kBootstrapSeed);
  const auto n = static_cast<std::uint32_t>(r.n);
  w.stats.resize(kBootstrapResamples);
  for (double& s : w.stats) {
    double resum = 0;
    for (std::uint32_t i = 0; i < n; ++i) resum += w.values[draw_index(rng, n)];
    s = resum / nd;
  }
  set_percentile_interval(r, w.stats, lo, hi);
  return r;
}

double interquartile_mean(const std::vector<double>& x) { return iqm_interval(x).mean; }

MeanInterval iqm_interval(const std::vector<double>& x) {
  Scratch& w = scratch();
  copy_finite(x, w.values);
  MeanInterval r;
  r.n = static_cast<int>(w.values.size());
  if (r.n == 0) {
    r.mean = r.low = r.high = std::nan("");
    return r;
  }
  std::sort(w.values.begin(), w.values.end());
  const size_t n = w.values.size();
  w.counts.assign(n, 1);
  r.mean = r.low = r.high = iqm_of_counts(w.values, w.counts, n);
  if (w.values.front() == w.values.back()) return r;
  pcg32 rng(kBootstrapSeed);
  w.stats.resize(kBootstrapResamples);
  for (double& s : w.stats) {
    std::fill(w.counts.begin(), w.counts.end(), 0u);
    for (size_t i = 0; i < n; ++i) ++w.counts[draw_index(rng, static_cast<std::uint32_t>(n))];
    s = iqm_of_counts(w.values, w.counts, n);
  }
  set_percentile_interval(r, w.stats, w.values.front(), w.values.back());
  return r;
}

double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y) {
  return improvement_interval(x, y).mean;
}

MeanInterval improvement_interval(const std::vector<double>& x, const std::vector<double>& y) {
  Scratch& w = scratch();
  copy_finite(x, w.values);
  copy_finite(y, w.other);
  MeanInterval r;
  r.n = static_cast<int>(std::min(w.values.size(), w.other.size()));
  if (r.n == 0) {
    r.mean = r.low = r.high = std::nan("");
    return r;
  }
  std::sort(w.values.begin(), w.values.end());
  std::sort(w.other.begin(), w.other.end());
  const size_t n = w.values.size(), m = w.other.size();
  // y values below x_i: [0, split_low[i]); equal to x_i: [split_low[i], split_high[i])
  w.split_low.resize(n);
  w.split_high.resize(n);
  for (size_t i = 0; i < n; ++i) {
    w.split_low[i] = static_cast<std::uint32_t>(std::lower_bound(w.other.begin(), w.other.end(), w.values[i]) - w.other.begin());
    w.split_high[i] = static_cast<std::uint32_t>(std::upper_bound(w.other.begin(), w.other.end(), w.values[i]) - w.other.begin());
  }
  w.counts.assign(n, 1);
  w.other_counts.assign(m, 1);
  w.prefix.resize(m + 1);
  const auto estimate = [&]() {
    w.prefix[0] = 0;
    for (size_t j = 0; j < m; ++j) w.prefix[j + 1] = w.prefix[j] + w.other_counts[j];
    double wins = 0;
    for (size_t i = 0; i < n; ++i)
      if (w.counts[i] != 0)
        wins += w.counts[i] * (w.prefix[w.split_low[i]] + 0.5 * (w.prefix[w.split_high[i]] - w.prefix[w.split_low[i]]));
    return std::clamp(wins / (static_cast<double>(n) * static_cast<double>(m)), 0.0, 1.0);
  };
  r.mean = r.low = r.high = estimate();
  // a constant comparison (every pair won, lost or tied alike) is the same on every resample
  if (w.values.back() < w.other.front() || w.values.front() > w.other.back() ||
      (w.values.front() == w.values.back() && w.other.front() == w.other.back()))
    return r;
  pcg32 rng(kBootstrapSeed);
  w.stats.resize(kBootstrapResamples);
  for (double& s : w.stats) {
    std::fill(w.counts.begin(), w.counts.end(), 0u);
    std::fill(w.other_counts.begin(), w.other_counts.end(), 0u);
    for (size_t i = 0; i < n; ++i) ++w.counts[draw_index(rng, static_cast<std::uint32_t>(n))];
    for (size_t j = 0; j < m; ++j) ++w.other_counts[draw_index(rng, static_cast<std::uint32_t>(m))];
    s = estimate();
  }
  set_percentile_interval(r, w.stats, 0.0, 1.0);
  return r;
}

std::vector<MeanInterval> performance_profile(const std::vector<double>& scores, const std::vector<double>& thresholds,
                                              ProfileSide side) {
  Scratch& w = scratch();
  copy_finite(scores, w.values);
  std::sort(w.values.begin(), w.values.end());
  const size_t n = w.values.size(), k = thresholds.size();
  std::vector<MeanInterval> out(k);
  if (n == 0) {
    for (MeanInterval& o : out) o.mean = o.low = o.high = std::nan("");
    return out;
  }
  // the runs counted for tau are the sorted positions [split, n) (above) or [0, split) (below)
  w.split_low.resize(k);
  for (size_t t = 0; t < k; ++t) {
    const auto it = side == ProfileSide::kAbove ? std::upper_bound(w.values.begin(), w.values.end(), thresholds[t])
                                                : std::lower_bound(w.values.begin(), w.values.end(), thresholds[t]);
    w.split_low[t] = static_cast<std::uint32_t>(it - w.values.begin());
  }
  const double nd = static_cast<double>(n);
  const auto fraction = [&](size_t t) {
    const double below = w.prefix[w.split_low[t]];
    return (side == ProfileSide::kAbove ? nd - below : below) / nd;
  };
  w.counts.assign(n, 1);
  w.prefix.resize(n + 1);
  for (size_t i = 0; i <= n; ++i) w.prefix[i] = static_cast<std::uint32_t>(i);
  for (size_t t = 0; t < k; ++t) {
    out[t].n = static_cast<int>(n);
    out[t].mean = out[t].low = out[t].high = fraction(t);
  }
  if (n < 2 || w.values.front() == w.values.back()) return out;
  pcg32 rng(kBootstrapSeed);
  const size_t b_count = kBootstrapResamples;
  w.stats.resize(b_count * k);  // resample b of threshold t at [t * b_count + b]
  for (size_t b = 0; b < b_count; ++b) {
    std::fill(w.counts.begin(), w.counts.end(), 0u);
    for (size_t i = 0; i < n; ++i) ++w.counts[draw_index(rng, static_cast<std::uint32_t>(n))];
    for (size_t i = 0; i < n; ++i) w.prefix[i + 1] = w.prefix[i] + w.counts[i];
    for (size_t t = 0; t < k; ++t) w.stats[t * b_count + b] = fraction(t);
  }
  std::vector<double> column(b_count);
  for (size_t t = 0; t < k; ++t) {
    std::copy_n(w.stats.begin() + static_cast<std::ptrdiff_t>(t * b_count), b_count, column.begin());
    set_percentile_interval(out[t], column, 0.0, 1.0);
  }
  return out;
}

}  // namespace cipg
