#pragma once
// Internal to paper/: how many claims each reading reproduces, and how certain those counts are.
// Counts are of learning-curve claims only (checks and diagnostics are counted apart); a claim that
// is not comparable under a reading (its profile ran too few iterations) is left out of that
// reading's denominator. The uncertainty of the counts comes from a bootstrap over runs: the runs
// are resampled with replacement, the same run indices for every experiment (runs that share a
// seed stay paired), and every claim is judged again by the same rules.

#include <cstdint>
#include <string>
#include <vector>

#include "paper/claims.h"

namespace cipg::report {

/// Verdicts of a set of claims under one variant.
struct VerdictCounts {
  int reproduced = 0, inconclusive = 0, not_reproduced = 0, not_comparable = 0;
  /// Claims with a verdict (the denominator): reproduced + inconclusive + not reproduced.
  int comparable() const { return reproduced + inconclusive + not_reproduced; }
  void add(Verdict v);
};

/// The counts per reading (paper_readings() order) of the learning-curve claims of `claims`
/// (evaluated under every reading, in that order).
struct ReadingCounts {
  std::vector<VerdictCounts> common;  ///< over the claims run under every reading
  std::vector<VerdictCounts> all;     ///< over every claim the reading ran
  std::vector<size_t> most;           ///< the reading(s) with the most reproduced common claims (several: a tie)
};
ReadingCounts count_readings(const std::vector<EvaluatedClaim>& claims);

/// The counts again on `resamples` bootstrap resamples of the runs.
struct CountUncertainty {
  int resamples = 0;
  /// [reading][resample]: reproduced common learning-curve claims.
  std::vector<std::vector<int>> reproduced;
  /// One claim under one reading whose verdict on the resamples is not always the observed one.
  struct Flip {
    const Claim* claim;
    size_t reading;
    Verdict observed;
    double fraction[4];  ///< share of resamples with each Verdict (enum order)
  };
  std::vector<Flip> flips;  ///< every claim and reading whose observed verdict occurs in fewer than 90% of resamples
};
/// Resamples the main experiments' runs `resamples` times (resample b draws from a generator seeded
/// with `seed` and b) and counts each reading's verdicts; `threads` workers (0 = all cores), the
/// result independent of them.
CountUncertainty resample_counts(const ReportContext& ctx, const std::vector<Claim>& table,
                                 const std::vector<EvaluatedClaim>& observed, int resamples, std::uint64_t seed,
                                 int threads);

}  // namespace cipg::report
