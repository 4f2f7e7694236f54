#include "paper/verdict.h"

#include <cmath>
#include <sstream>

namespace cipg::report {
namespace {

std::string number(double x, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

bool below_low(const Region& r, double v) { return r.low_open ? v <= r.low : v < r.low; }
bool above_high(const Region& r, double v) { return r.high_open ? v >= r.high : v > r.high; }

}  // namespace

bool Region::contains(double v) const { return !std::isnan(v) && !below_low(*this, v) && !above_high(*this, v); }

std::string Region::text(int digits) const {
  const bool bounded_below = std::isfinite(low), bounded_above = std::isfinite(high);
  if (bounded_below && bounded_above)
    return std::string(low_open ? "(" : "[") + number(low, digits) + ", " + number(high, digits) +
           (high_open ? ")" : "]");
  if (bounded_below) return (low_open ? "> " : ">= ") + number(low, digits);
  if (bounded_above) return (high_open ? "< " : "<= ") + number(high, digits);
  return "any value";
}

Verdict judge(const MeanInterval& m, const Region& region) {
  if (m.n == 0 || std::isnan(m.mean) || std::isnan(m.low) || std::isnan(m.high)) return Verdict::not_comparable;
  // a region is convex: the interval lies inside it when both ends do
  if (region.contains(m.low) && region.contains(m.high)) return Verdict::reproduced;
  if (above_high(region, m.low) || below_low(region, m.high)) return Verdict::not_reproduced;
  return Verdict::inconclusive;
}

Verdict all_of(std::span<const Verdict> parts) {
  if (parts.empty()) return Verdict::not_comparable;
  bool any_inconclusive = false, any_not = false;
  for (Verdict v : parts) {
    if (v == Verdict::not_comparable) return Verdict::not_comparable;
    any_not = any_not || v == Verdict::not_reproduced;
    any_inconclusive = any_inconclusive || v == Verdict::inconclusive;
  }
  return any_not ? Verdict::not_reproduced : any_inconclusive ? Verdict::inconclusive : Verdict::reproduced;
}

Verdict at_least(std::span<const Verdict> parts, size_t need) {
  if (parts.empty()) return Verdict::not_comparable;
  size_t yes = 0, cannot = 0;
  for (Verdict v : parts) {
    yes += v == Verdict::reproduced ? 1 : 0;
    cannot += v == Verdict::not_reproduced || v == Verdict::not_comparable ? 1 : 0;
  }
  if (yes >= need) return Verdict::reproduced;
  if (parts.size() - cannot < need) return Verdict::not_reproduced;
  return Verdict::inconclusive;
}

std::string verdict_name(Verdict v) {
  switch (v) {
    case Verdict::reproduced:
      return "reproduced";
    case Verdict::inconclusive:
      return "inconclusive";
    case Verdict::not_reproduced:
      return "not reproduced";
    case Verdict::not_comparable:
      break;
  }
  return "not comparable";
}

}  // namespace cipg::report
