#include "experiments/budget.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "core/error.h"
#include "experiments/runner.h"

namespace cipg {
namespace {

// Memory of one finished run held until its experiment's tables are written: its per-iteration
// metrics (with the chain's per-state probabilities), its final policy and the bookkeeping.
double run_bytes(const ExperimentSpec& spec) {
  const double per_iteration = static_cast<double>(sizeof(IterationMetrics)) + 8.0 * 64;  // <= 64 states
  const double policy = 8.0 * 64 * 8;                                                      // n x m, generous
  return (spec.iterations + 1) * per_iteration + policy + static_cast<double>(sizeof(RunResult)) + 256;
}

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
}

}  // namespace

WorkEstimate estimate_work(const std::vector<const ExperimentSpec*>& specs, const std::vector<long long>& runs_to_compute) {
  WorkEstimate e;
  for (size_t i = 0; i < specs.size(); ++i) {
    const ExperimentSpec& spec = *specs[i];
    const long long runs = runs_to_compute.empty() ? spec.runs : runs_to_compute[i];
    e.runs += runs;
    e.cpu_seconds += static_cast<double>(runs) * estimated_cost(spec) * kSecondsPerCostUnit;
    e.bytes += static_cast<double>(spec.runs) * run_bytes(spec);
  }
  return e;
}

std::string format_seconds(double s) {
  char buf[64];
  if (!std::isfinite(s)) return "unbounded";
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else if (s < 2 * 86400) std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  else if (s < 2 * 365 * 86400.0) std::snprintf(buf, sizeof buf, "%.0f days", s / 86400);
  else std::snprintf(buf, sizeof buf, "%.2g years", s / (365 * 86400.0));
  return buf;
}

std::string format_bytes(double b) {
  char buf[64];
  if (b < 1e6) std::snprintf(buf, sizeof buf, "%.0f kB", b / 1e3);
  else if (b < 1e9) std::snprintf(buf, sizeof buf, "%.0f MB", b / 1e6);
  else std::snprintf(buf, sizeof buf, "%.3g GB", b / 1e9);
  return buf;
}

void check_budget(const WorkEstimate& e, const BudgetLimits& limits, bool force, const std::string& what) {
  const double wall = e.cpu_seconds / std::max(1, limits.threads);
  const double max_bytes = limits.max_bytes > 0 ? limits.max_bytes : 0.5 * physical_memory_bytes();
  const std::string estimate = std::to_string(e.runs) + " runs, about " + format_seconds(e.cpu_seconds) +
                               " of CPU (" + format_seconds(wall) + " on " + std::to_string(std::max(1, limits.threads)) +
                               " threads) and " + format_bytes(e.bytes) + " of results in memory";
  if (force || wall > kAnnounceWallSeconds)  // long work never starts without a word
    std::cerr << "cipg: " << what << ": the estimate is " << estimate << (force ? " (--force: no bound applies)" : "")
              << '\n';
  if (force) return;
  if (e.bytes > max_bytes)
    throw InputError(what + ": the estimate is " + estimate + ", above the memory bound of " + format_bytes(max_bytes) +
                     " (half of this machine's); reduce runs, iterations or cells, or pass --force to start anyway");
  if (wall > limits.max_wall_seconds)
    throw InputError(what + ": the estimate is " + estimate + ", above the bound of " +
                     format_seconds(limits.max_wall_seconds) +
                     " of wall time; reduce runs, iterations, samples or evaluation episodes, or pass --force to start "
                     "anyway (the estimate is good to a factor of about 4)");
}

}  // namespace cipg
