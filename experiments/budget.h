#pragma once
// The budget check before work: an estimate of the CPU time and memory a set of experiments needs,
// from the scheduler's cost model, and a refusal (with the estimate) of what cannot fit in the
// machine's memory or would take longer than a stated bound, unless forced.

#include <string>
#include <vector>

#include "experiments/experiment.h"

namespace cipg {

/// What a set of experiments is expected to cost.
struct WorkEstimate {
  long long runs = 0;        ///< runs to compute
  double cpu_seconds = 0;    ///< expected CPU time (cost model x seconds per cost unit)
  double bytes = 0;          ///< peak memory of the results held until the tables are written
};

/// Seconds of CPU per unit of estimated_cost, measured on the paper profile (analytic): 116 s of
/// CPU for 9.1e7 units on a 2-core AMD EPYC (1.3e-6 s; per experiment 2e-7 to 4e-6).
inline constexpr double kSecondsPerCostUnit = 1.3e-6;

/// The estimate for computing `runs_to_compute[i]` runs of `specs[i]` (all runs when empty).
WorkEstimate estimate_work(const std::vector<const ExperimentSpec*>& specs, const std::vector<long long>& runs_to_compute = {});

/// Limits of the budget check.
struct BudgetLimits {
  int threads = 1;                    ///< worker threads the work is spread over
  double max_wall_seconds = 86400;    ///< refuse above this expected wall time (24 h)
  double max_bytes = 0;               ///< refuse above this memory; 0 = half the machine's physical memory
};

/// Expected wall time above which the estimate is printed on stderr before the work starts.
inline constexpr double kAnnounceWallSeconds = 600;

/// Throws InputError naming `what`, the estimate and the bound exceeded, unless the estimate fits
/// `limits` or `force` is set (`--force`); prints the estimate when the work is long or forced.
void check_budget(const WorkEstimate& estimate, const BudgetLimits& limits, bool force, const std::string& what);

/// "3.2 h", "45 s", "12 d": a duration for messages.
std::string format_seconds(double seconds);
/// "1.5 GB", "12 MB": a size for messages.
std::string format_bytes(double bytes);

}  // namespace cipg
