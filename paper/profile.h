#pragma once
// How much of the paper's protocol `cipg reproduce` runs: the named profiles scale each paper
// task's own protocol (tasks/task.h), so the paper's numbers live once, in the task table.

#include <string>
#include <vector>

#include "tasks/task.h"

namespace cipg {

/// A reproduction profile.
struct ReproduceProfile {
  std::string name;
  int runs = 20;               ///< independent runs per experiment [paper]
  int eval_episodes = 100;     ///< evaluation episodes per iteration [paper]
  double iteration_fraction = 1;  ///< share of each task's iterations (rounded, at least 1)
  int iterations = 0;          ///< > 0: this many iterations on every task instead
  int samples = 0;             ///< > 0: samples per iteration on every task instead of the task's
  int fig2_runs = 20, fig2_samples = 5000;  ///< [paper]
  bool ablations = true;       ///< run the OPEN-choice ablations
  int ablation_runs = 10;
  int ablation_episodes = 20;
  bool sensitivity = true;     ///< run the sensitivity variants (paper/sensitivity.h)
  int sensitivity_runs = 10;   ///< runs of a sensitivity row at the sensitivity scale
  int sensitivity_episodes = 20;  ///< evaluation episodes of a sensitivity row at the sensitivity scale
  int count_resamples = 100;   ///< bootstrap resamples of the runs behind the counts' uncertainty (0: none)

  /// Iterations of `task` under this profile.
  int task_iterations(const Task& task) const;
  /// Samples per iteration of `task` under this profile.
  int task_samples(const Task& task) const;
};

/// The named profiles: "paper" (the paper's protocol; also the default), "quick" (half the
/// iterations, 5 runs), "tiny" (a smoke test of every artefact in seconds). Throws InputError for
/// other names.
ReproduceProfile reproduce_profile(const std::string& name);
/// Names of the profiles.
std::vector<std::string> reproduce_profile_names();

}  // namespace cipg
