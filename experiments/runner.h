#pragma once
// Runs many independent runs on a pool of threads. Each run is a pure function of its experiment
// and run index (its seed is derived from them), and results are delivered per run, so the output
// is bit-identical whatever the number of threads or the order of completion.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/interrupt.h"  // install_interrupt_handlers, interrupt_requested, request_interrupt
#include "experiments/experiment.h"

namespace cipg {

/// One run to execute.
struct RunTask {
  const ExperimentSpec* spec = nullptr;
  int run = 0;
};

/// How to execute a task list.
struct RunnerOptions {
  int threads = 0;         ///< 0 = all hardware threads
  bool progress = true;    ///< progress on stderr (core/progress.h: redrawn on a terminal, lines elsewhere)
  std::string label;       ///< what the progress line is of ("run", "reproduce", "sweep")
  /// Called with (task index, metrics) for every evaluated iteration of every task, serialised
  /// under the runner's lock, as soon as the iteration is done (live logs); may be empty.
  std::function<void(size_t, const IterationMetrics&)> on_iteration;
};

/// Executes `tasks` in parallel (largest first); `on_done(index, result)` is called once per
/// completed run, serialised under a lock. Runs abandoned because of an interrupt (see
/// interrupt_requested) are not delivered. Returns the number of runs completed.
size_t run_tasks(const std::vector<RunTask>& tasks, const RunnerOptions& options,
                 const std::function<void(size_t, RunResult&&)>& on_done);

/// Relative cost estimate of one run, for scheduling and the progress estimate.
double estimated_cost(const ExperimentSpec& spec);

/// Number of threads `requested` resolves to (0 = hardware concurrency, at least 1).
int resolve_threads(int requested);

}  // namespace cipg
