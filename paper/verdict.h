#pragma once
// Internal to paper/: the three-way verdict rule of REPORT.md. A claim's statistic (a mean over
// runs, a paired difference, a crossing sample) comes with a 95% interval; the claim names the
// region of values that supports it. The interval inside the region: reproduced; outside it (no
// value in common): not reproduced; straddling its edge: inconclusive. The region is data of the
// claim table (paper/claims.h), and the same Region object both decides and is printed beside the
// claim, so the printed threshold is the one that decided.

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "experiments/stats.h"

namespace cipg::report {

/// What REPORT.md says of a claim (or of one part of it).
enum class Verdict { reproduced, inconclusive, not_reproduced, not_comparable };

/// An interval of the real line, each end open or closed, either end possibly infinite.
struct Region {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  bool low_open = false, high_open = false;

  /// (x, inf): "> x".
  static Region above(double x) { return {x, std::numeric_limits<double>::infinity(), true, false}; }
  /// (-inf, x): "< x".
  static Region below(double x) { return {-std::numeric_limits<double>::infinity(), x, false, true}; }
  /// [low, high].
  static Region between(double low, double high) { return {low, high, false, false}; }
  /// "about x": [x / factor, x * factor] (x > 0).
  static Region about(double x, double factor) { return between(x / factor, x * factor); }

  /// True if v lies in the region.
  bool contains(double v) const;
  /// "[0.133, 0.3]", "> 0", "< 800", ">= 0.99", "any value" (`digits` significant digits).
  std::string text(int digits = 4) const;
};

/// The rule: the interval [m.low, m.high] inside `region` -> reproduced, no point in common ->
/// not reproduced, else inconclusive; no finite value (m.n == 0 or a NaN mean) -> not comparable.
Verdict judge(const MeanInterval& m, const Region& region);

/// A claim of several parts holds when every part does (three-valued "and"): any part not
/// comparable -> not comparable; else any not reproduced -> not reproduced; else any
/// inconclusive -> inconclusive; else reproduced. An empty list is not comparable.
Verdict all_of(std::span<const Verdict> parts);

/// "At least `need` of the parts": reproduced when at least `need` parts are reproduced; not
/// reproduced when so many parts are not reproduced that fewer than `need` can be; else
/// inconclusive. Parts not comparable count as not reproducible here (they cannot help).
Verdict at_least(std::span<const Verdict> parts, size_t need);

/// "reproduced", "inconclusive", "not reproduced", "not comparable".
std::string verdict_name(Verdict v);

}  // namespace cipg::report
