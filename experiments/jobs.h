#pragma once
// Executing experiments into output folders, resumably: each experiment folder holds its resolved
// configuration, one record per finished run (written atomically as soon as the run ends), and,
// once every run is there, the tables and figures. An interrupted job leaves a STATUS file that
// says which runs are missing; running it again with resume = true computes only those.
//
// Folder layout of one experiment:
//   config.toml         resolved configuration (cipg run --config reads it back)
//   runs/run_NNN.json   per-run record (exact values; what --resume reuses)
//   policies/run_NNN.json  final policy of each run (cipg render / rollout --policy)
//   raw.csv runs.csv summary.csv   tables (see write_result_tables)
//   figures/*.png|svg   per-iteration metrics with 95% intervals (if figures are requested)
//   STATUS              "complete", or what is missing

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/experiment.h"
#include "experiments/runner.h"

namespace cipg {

/// One experiment and the folder it writes.
struct ExperimentJob {
  ExperimentSpec spec;
  std::filesystem::path dir;
};

/// What a set of jobs produced.
struct JobsOutcome {
  bool complete = false;                     ///< every run of every job finished
  std::vector<std::vector<RunResult>> runs;  ///< per job, the finished runs in run order
  size_t computed = 0;                       ///< runs computed now (not read back)
  size_t reused = 0;                         ///< runs read back from earlier records
  std::vector<std::string> warnings;         ///< e.g. figures that could not be drawn
};

/// Runs every missing run of every job in one parallel pool, writing as it goes. With `resume`
/// false a job folder must be empty or absent; with `resume` true its config.toml must match.
JobsOutcome execute_jobs(const std::vector<ExperimentJob>& jobs, const RunnerOptions& options, bool resume,
                         bool figures = true);

/// Writes the per-experiment figures of finished runs into dir/figures; returns warnings.
std::vector<std::string> write_experiment_figures(const ExperimentJob& job, const std::vector<RunResult>& runs);

}  // namespace cipg
