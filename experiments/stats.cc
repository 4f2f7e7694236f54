#include "experiments/stats.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include <pcg_random.hpp>

namespace cipg {

namespace {

constexpr double kLowQuantile = 0.025, kHighQuantile = 0.975;
constexpr size_t kResamples = kBootstrapResamples;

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
  std::vector<double> values, other, stats, counts;
  std::vector<std::uint32_t> split_low, split_high;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// The resamples of n sorted runs, one after another: next() returns resample b's counts (how
// often it draws run i, at [i * stride()]) for b = 0, 1, ... in turn. They depend on n and the
// stream only (the generator starts from kBootstrapSeed). For a few small n each thread keeps the
// whole table, run-major (counts[i * kBootstrapResamples + b]), so a statistic linear in the counts
// runs over all resamples at once; larger n draw each resample when it is asked for, in the same
// order of the generator (hence the same counts), so memory stays O(n) whatever the run count.
class Resamples {
 public:
  static constexpr size_t kCachedRuns = 64, kCachedTables = 16;

  Resamples(size_t n, std::uint64_t stream) : n_(n), rng_(kBootstrapSeed, stream) {
    thread_local std::vector<std::pair<std::pair<size_t, std::uint64_t>, std::vector<double>>> cache;
    if (n > kCachedRuns) return;
    for (const auto& [key, table] : cache)
      if (key.first == n && key.second == stream) {
        table_ = table.data();
        return;
      }
    if (cache.size() >= kCachedTables) return;  // never evicted: a caller may hold a cached table
    std::vector<double> table(kResamples * n, 0.0);
    for (size_t b = 0; b < kResamples; ++b)
      for (size_t i = 0; i < n; ++i) table[draw_index(rng_, static_cast<std::uint32_t>(n)) * kResamples + b] += 1;
    cache.emplace_back(std::make_pair(n, stream), std::move(table));
    table_ = cache.back().second.data();
  }
  /// The whole run-major table, or nullptr when resamples are drawn one at a time.
  const double* table() const { return table_; }
  size_t stride() const { return table_ ? kResamples : 1; }
  /// The counts of the next resample.
  const double* next() {
    if (table_) return table_ + b_++;
    one_.assign(n_, 0.0);
    for (size_t i = 0; i < n_; ++i) one_[draw_index(rng_, static_cast<std::uint32_t>(n_))] += 1;
    return one_.data();
  }

 private:
  size_t n_;
  pcg32 rng_;
  const double* table_ = nullptr;
  size_t b_ = 0;
  std::vector<double> one_;
};

void copy_finite(const std::vector<double>& x, std::vector<double>& out) {
  out.clear();
  for (double v : x)
    if (std::isfinite(v)) out.push_back(v);
}

// The smallest `keep` values of s in ascending order (keep <= s.size()), by a bounded max-heap: one
// comparison per value once the heap is full, far cheaper than a selection over all resamples.
template <class Less>
void smallest(const std::vector<double>& s, size_t keep, Less less, std::vector<double>& heap) {
  heap.clear();
  for (double v : s) {
    if (heap.size() < keep) {
      heap.push_back(v);
      std::push_heap(heap.begin(), heap.end(), less);
    } else if (less(v, heap.front())) {
      std::pop_heap(heap.begin(), heap.end(), less);
      heap.back() = v;
      std::push_heap(heap.begin(), heap.end(), less);
    }
  }
  std::sort_heap(heap.begin(), heap.end(), less);
}

// Fills low/high of `r` with the percentile interval of the resampled statistics s, inside [lo, hi]:
// the order statistics at positions (size - 1) q, interpolated linearly.
void set_percentile_interval(MeanInterval& r, const std::vector<double>& s, double lo, double hi) {
  thread_local std::vector<double> heap;
  const size_t count = s.size();
  const double last = static_cast<double>(count - 1);
  const double h_low = last * kLowQuantile, h_high = last * kHighQuantile;
  const size_t k_low = static_cast<size_t>(std::floor(h_low)), k_high = static_cast<size_t>(std::floor(h_high));
  const auto interpolate = [](double a, double b, double frac) { return frac == 0 ? a : a + frac * (b - a); };
  // ascending: ranks 0 .. k_low + 1
  smallest(s, std::min(count, k_low + 2), std::less<double>(), heap);
  r.low = interpolate(heap[k_low], heap[std::min(k_low + 1, heap.size() - 1)], h_low - static_cast<double>(k_low));
  // descending: ranks count - 1 down to k_high, so rank k_high sits at count - 1 - k_high
  smallest(s, count - k_high, std::greater<double>(), heap);
  const size_t at = count - 1 - k_high;
  r.high = interpolate(heap[at], heap[at == 0 ? 0 : at - 1], h_high - static_cast<double>(k_high));
  r.low = std::clamp(r.low, lo, hi);
  r.high = std::clamp(r.high, lo, hi);
}

// The interquartile mean of sorted values taken counts[i * stride] times each (sum of counts = n).
double iqm_of_counts(const std::vector<double>& sorted, const double* counts, size_t stride) {
  const double nd = static_cast<double>(sorted.size()), from = 0.25 * nd, to = 0.75 * nd;
  double sum = 0, pos = 0;
  for (size_t i = 0; i < sorted.size() && pos < to; ++i) {
    const double next = pos + counts[i * stride];
    const double overlap = std::min(next, to) - std::max(pos, from);
    if (overlap > 0) sum += overlap * sorted[i];
    pos = next;
  }
  return std::clamp(sum / (to - from), sorted.front(), sorted.back());
}

// Copies the finite values of x, sorted, into out; returns their count.
size_t sorted_finite(const std::vector<double>& x, std::vector<double>& out) {
  copy_finite(x, out);
  std::sort(out.begin(), out.end());  // an interval depends on the values, not their order
  return out.size();
}

MeanInterval no_values() {
  MeanInterval r;
  r.mean = r.low = r.high = std::nan("");
  return r;
}

}  // namespace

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
  const size_t n = sorted_finite(x, w.values);
  if (n == 0) return no_values();
  MeanInterval r;
  r.n = static_cast<int>(n);
  const double lo = w.values.front(), hi = w.values.back();
  if (lo == hi) {
    r.mean = r.low = r.high = lo;
    return r;
  }
  double sum = 0;
  for (double v : w.values) sum += v;
  const double nd = static_cast<double>(n);
  r.mean = std::clamp(sum / nd, lo, hi);
  Resamples resamples(n, 0);
  w.stats.assign(kResamples, 0.0);
  double* sums = w.stats.data();
  if (const double* counts = resamples.table()) {
    for (size_t i = 0; i < n; ++i) {  // each resample's sum in run order; vectorised across resamples
      const double v = w.values[i], *c = counts + i * kResamples;
      for (size_t b = 0; b < kResamples; ++b) sums[b] += c[b] * v;
    }
  } else {
    for (size_t b = 0; b < kResamples; ++b) {  // the same sums, one resample at a time
      const double* c = resamples.next();
      for (size_t i = 0; i < n; ++i) sums[b] += c[i] * w.values[i];
    }
  }
  for (double& s : w.stats) s /= nd;
  set_percentile_interval(r, w.stats, lo, hi);
  return r;
}

double interquartile_mean(const std::vector<double>& x) {
  Scratch& w = scratch();
  if (sorted_finite(x, w.values) == 0) return std::nan("");
  w.counts.assign(w.values.size(), 1.0);
  return iqm_of_counts(w.values, w.counts.data(), 1);
}

MeanInterval iqm_interval(const std::vector<double>& x) {
  Scratch& w = scratch();
  const size_t n = sorted_finite(x, w.values);
  if (n == 0) return no_values();
  MeanInterval r;
  r.n = static_cast<int>(n);
  w.counts.assign(n, 1.0);
  r.mean = r.low = r.high = iqm_of_counts(w.values, w.counts.data(), 1);
  if (w.values.front() == w.values.back()) return r;
  Resamples resamples(n, 0);
  w.stats.resize(kResamples);
  for (size_t b = 0; b < kResamples; ++b) w.stats[b] = iqm_of_counts(w.values, resamples.next(), resamples.stride());
  set_percentile_interval(r, w.stats, w.values.front(), w.values.back());
  return r;
}

double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y) {
  return improvement_interval(x, y).mean;
}

MeanInterval improvement_interval(const std::vector<double>& x, const std::vector<double>& y) {
  Scratch& w = scratch();
  const size_t n = sorted_finite(x, w.values), m = sorted_finite(y, w.other);
  if (n == 0 || m == 0) return no_values();
  MeanInterval r;
  r.n = static_cast<int>(std::min(n, m));
  // y values below x_i: [0, split_low[i]); equal to x_i: [split_low[i], split_high[i])
  w.split_low.resize(n);
  w.split_high.resize(n);
  for (size_t i = 0; i < n; ++i) {
    w.split_low[i] = static_cast<std::uint32_t>(std::lower_bound(w.other.begin(), w.other.end(), w.values[i]) - w.other.begin());
    w.split_high[i] = static_cast<std::uint32_t>(std::upper_bound(w.other.begin(), w.other.end(), w.values[i]) - w.other.begin());
  }
  w.counts.resize(m + 1);  // prefix sums of the y counts of one resample
  const auto estimate = [&](const double* cx, const double* cy, size_t stride_x, size_t stride_y) {
    w.counts[0] = 0;
    for (size_t j = 0; j < m; ++j) w.counts[j + 1] = w.counts[j] + cy[j * stride_y];
    double wins = 0;
    for (size_t i = 0; i < n; ++i) {
      const double below = w.counts[w.split_low[i]], tied = w.counts[w.split_high[i]] - below;
      wins += cx[i * stride_x] * (below + 0.5 * tied);
    }
    return std::clamp(wins / (static_cast<double>(n) * static_cast<double>(m)), 0.0, 1.0);
  };
  const std::vector<double> ones(std::max(n, m), 1.0);
  r.mean = r.low = r.high = estimate(ones.data(), ones.data(), 1, 1);
  // a constant comparison (every pair won, lost or tied alike) is the same on every resample
  if (w.values.back() < w.other.front() || w.values.front() > w.other.back() ||
      (w.values.front() == w.values.back() && w.other.front() == w.other.back()))
    return r;
  Resamples rx(n, 0);
  Resamples ry(m, 1);  // the runs of y resampled independently of those of x
  w.stats.resize(kResamples);
  for (size_t b = 0; b < kResamples; ++b) {
    const double* cx = rx.next();
    const double* cy = ry.next();
    w.stats[b] = estimate(cx, cy, rx.stride(), ry.stride());
  }
  set_percentile_interval(r, w.stats, 0.0, 1.0);
  return r;
}

namespace {

// The q quantile of sorted values (numpy's linear interpolation between order statistics).
double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const size_t k = static_cast<size_t>(std::floor(h));
  const double a = sorted[k], b = sorted[std::min(k + 1, sorted.size() - 1)], frac = h - static_cast<double>(k);
  return frac == 0 || a == b ? a : a + frac * (b - a);
}

// The same quantile of unsorted values, by selection (the values are reordered).
double select_quantile(std::vector<double>& values, double q) {
  const double h = static_cast<double>(values.size() - 1) * q;
  const size_t k = static_cast<size_t>(std::floor(h));
  const double frac = h - static_cast<double>(k);
  const auto kth = values.begin() + static_cast<std::ptrdiff_t>(k);
  std::nth_element(values.begin(), kth, values.end());
  const double a = *kth;
  if (frac == 0 || k + 1 >= values.size()) return a;
  const double b = *std::min_element(kth + 1, values.end());
  return a == b ? a : a + frac * (b - a);
}

}  // namespace

MeanInterval studentized_mean_interval(const std::vector<double>& x, Bounds bounds) {
  Scratch& w = scratch();
  const size_t n = sorted_finite(x, w.values);
  if (n == 0) return no_values();
  MeanInterval r;
  r.n = static_cast<int>(n);
  double sum = 0;
  for (double v : w.values) sum += v;
  const double nd = static_cast<double>(n);
  r.mean = r.low = r.high = std::clamp(sum / nd, w.values.front(), w.values.back());
  if (w.values.front() == w.values.back()) return r;
  // centred values keep the sums of squares free of cancellation
  w.other.resize(n);
  double ss = 0;
  for (size_t i = 0; i < n; ++i) {
    w.other[i] = w.values[i] - r.mean;
    ss += w.other[i] * w.other[i];
  }
  const double sample_var = ss / (nd - 1), se = std::sqrt(sample_var / nd);
  Resamples resamples(n, 0);
  w.stats.assign(kResamples, 0.0);
  w.counts.assign(kResamples, 0.0);
  double* sums = w.stats.data();
  double* squares = w.counts.data();
  if (const double* counts = resamples.table()) {
    for (size_t i = 0; i < n; ++i) {
      const double u = w.other[i], u2 = u * u, *c = counts + i * kResamples;
      for (size_t b = 0; b < kResamples; ++b) {
        sums[b] += c[b] * u;
        squares[b] += c[b] * u2;
      }
    }
  } else {
    for (size_t b = 0; b < kResamples; ++b) {
      const double* c = resamples.next();
      for (size_t i = 0; i < n; ++i) {
        sums[b] += c[i] * w.other[i];
        squares[b] += c[i] * w.other[i] * w.other[i];
      }
    }
  }
  for (size_t b = 0; b < kResamples; ++b) {
    const double shift = sums[b] / nd;  // mean*_b - mean
    const double var = std::max(0.0, (squares[b] - sums[b] * shift) / (nd - 1));
    // a resample of one repeated value has no spread of its own (its computed variance is rounding,
    // at most ~1e-16 of the sample's): it is studentized by the sample's se (t = +-inf instead would
    // stretch the interval to a bound whenever runs pile up at one value, e.g. success 1)
    const double se_b = var > 1e-10 * sample_var ? std::sqrt(var / nd) : se;
    sums[b] = shift / se_b;
  }
  const double t_low = select_quantile(w.stats, kLowQuantile), t_high = select_quantile(w.stats, kHighQuantile);
  r.low = std::clamp(r.mean - t_high * se, bounds.low, bounds.high);
  r.high = std::clamp(r.mean - t_low * se, bounds.low, bounds.high);
  r.mean = std::clamp(r.mean, bounds.low, bounds.high);
  return r;
}

MeanInterval percentile_bootstrap(size_t n, const std::function<double(const std::vector<double>& weights)>& statistic) {
  if (n == 0) return no_values();
  MeanInterval r;
  r.n = static_cast<int>(n);
  std::vector<double> w(n, 1.0);
  r.mean = r.low = r.high = statistic(w);
  if (n < 2) return r;
  Resamples resamples(n, 0);
  std::vector<double> stats(kResamples);
  for (size_t b = 0; b < kResamples; ++b) {
    const double* c = resamples.next();
    for (size_t i = 0; i < n; ++i) w[i] = c[i * resamples.stride()];
    const double v = statistic(w);
    stats[b] = std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
  }
  std::sort(stats.begin(), stats.end());
  r.low = quantile_of_sorted(stats, kLowQuantile);
  r.high = quantile_of_sorted(stats, kHighQuantile);
  return r;
}

std::vector<double> paired_differences(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> d;
  const size_t n = std::min(x.size(), y.size());
  d.reserve(n);
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) d.push_back(x[i] - y[i]);
  return d;
}

MeanInterval paired_difference_interval(const std::vector<double>& x, const std::vector<double>& y, Bounds bounds) {
  return studentized_mean_interval(paired_differences(x, y), bounds);
}

MeanInterval paired_improvement_interval(const std::vector<double>& x, const std::vector<double>& y) {
  const std::vector<double> d = paired_differences(x, y);
  if (d.empty()) return no_values();
  double k = 0;
  for (double v : d) k += v > 0 ? 1.0 : v == 0 ? 0.5 : 0.0;
  const double n = static_cast<double>(d.size()), z = 1.959964, z2 = z * z;
  MeanInterval r;
  r.n = static_cast<int>(d.size());
  r.mean = k / n;
  const double centre = (k + z2 / 2) / (n + z2);
  const double half = z * std::sqrt(k * (n - k) / n + z2 / 4) / (n + z2);
  r.low = std::clamp(centre - half, 0.0, r.mean);
  r.high = std::clamp(centre + half, r.mean, 1.0);
  return r;
}

std::vector<MeanInterval> performance_profile(const std::vector<double>& scores, const std::vector<double>& thresholds,
                                              ProfileSide side) {
  Scratch& w = scratch();
  const size_t n = sorted_finite(scores, w.values), k = thresholds.size();
  if (n == 0) return std::vector<MeanInterval>(k, no_values());
  // the runs counted for tau are the sorted positions [split, n) (above) or [0, split) (below)
  w.split_low.resize(k);
  for (size_t t = 0; t < k; ++t) {
    const auto it = side == ProfileSide::kAbove ? std::upper_bound(w.values.begin(), w.values.end(), thresholds[t])
                                                : std::lower_bound(w.values.begin(), w.values.end(), thresholds[t]);
    w.split_low[t] = static_cast<std::uint32_t>(it - w.values.begin());
  }
  const double nd = static_cast<double>(n);
  w.counts.resize(n + 1);  // prefix sums of one resample's counts
  const auto fraction = [&](size_t t) {
    const double below = w.counts[w.split_low[t]];
    return (side == ProfileSide::kAbove ? nd - below : below) / nd;
  };
  std::vector<MeanInterval> out(k);
  for (size_t i = 0; i <= n; ++i) w.counts[i] = static_cast<double>(i);
  for (size_t t = 0; t < k; ++t) {
    out[t].n = static_cast<int>(n);
    out[t].mean = out[t].low = out[t].high = fraction(t);
  }
  if (w.values.front() == w.values.back()) return out;
  Resamples resamples(n, 0);
  const size_t b_count = kResamples;
  w.stats.resize(b_count * k);  // resample b of threshold t at [t * b_count + b]
  for (size_t b = 0; b < b_count; ++b) {
    const double* counts = resamples.next();
    const size_t stride = resamples.stride();
    for (size_t i = 0; i < n; ++i) w.counts[i + 1] = w.counts[i] + counts[i * stride];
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
