#pragma once
// `cipg compare DIR...`: result folders of one task side by side, with the report's statistics
// (experiments/stats.h, docs/statistics.md): learning curves with 95% bands, a final-iteration
// table with mean and interquartile mean and their intervals, the probability of improvement of
// each against each, and a performance profile. Folders are comparable only under one protocol:
// the same task and backend, environment parameters, samples per iteration, iterations, discount
// and evaluation (episodes, greedy or not, step limit); anything else is refused naming the
// difference.
//
// Output folder:
//   compare.md                 the report (tables, figure links)
//   final.csv                  per folder and metric: final-iteration mean, IQM and intervals
//   improvement.csv            per ordered pair: P(row better than column) and its interval
//   figures/curves-<metric>    per-iteration mean with its band, one curve per folder
//   figures/profile-<metric>   performance profile of the final iteration

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/experiment.h"
#include "experiments/metrics.h"
#include "experiments/stats.h"

namespace cipg {

/// What to compare and how.
struct CompareOptions {
  /// The metric of the final-iteration statistics, improvement and profile; empty = the task's
  /// first of mean_return, success_rate, mean_steps, mse_vpi (in the task's metric list).
  std::string metric;
  bool figures = true;  ///< draw the figures (gnuplot)
};

/// One result folder read back: its configuration and, per iteration 0..T, the metric values of
/// its non-diverged runs (in run order).
struct ComparedFolder {
  std::filesystem::path dir;
  ExperimentSpec spec;
  std::string label;          ///< the algorithm, or "algorithm (folder)" when two folders share one
  int runs = 0, diverged = 0;  ///< runs in raw.csv; those that diverged (left out of every statistic)
  /// values[metric index][iteration][k]: the finite values of the k-th used run (NaN skipped)
  std::vector<std::vector<std::vector<double>>> values;
};

/// Whether larger values of `metric` are better on a task whose environment has `goal`
/// (mean_return, success_rate; mean_steps on a survival task) or smaller ones (mean_steps on a
/// reach task, the value errors).
bool higher_is_better(const std::string& metric, EnvSpec::Goal goal);

/// The first protocol difference between `a` and `b` ("eval_episodes: 20 in A, 100 in B"), or "".
std::string protocol_difference(const ExperimentSpec& a, const ExperimentSpec& b);

/// What compare_folders computed, for the caller to print.
struct Comparison {
  std::string markdown;               ///< compare.md
  std::string summary;                ///< the final-iteration table of the chosen metric, plain text
  std::vector<std::string> warnings;  ///< figures that could not be drawn
};

/// Reads `dirs` (complete result folders of `cipg run`, a reproduction's or a sweep's experiment
/// folders), checks that their protocols agree, and writes the comparison into `out` (created if
/// missing). Throws InputError naming the folder and what is wrong (not a result folder, not
/// complete, another protocol, an unknown metric).
Comparison compare_folders(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out,
                           const CompareOptions& options);

}  // namespace cipg
