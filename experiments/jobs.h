#pragma once
// Executing experiments into output folders, resumably: each experiment folder holds its resolved
// configuration, one record per finished run (written atomically as soon as the run ends), and,
// once every run is there, the tables and figures. A finished run is not held in memory: its record
// is the result, and the tables are written from the records read back one at a time, so memory
// per run does not grow with the number of runs (only the few scalars per run and iteration that
// the summary averages are kept while a job's tables are written). An interrupted job leaves a STATUS file that
// says which runs are missing; running it again with resume = true computes only those.
//
// Folder layout of one experiment:
//   config.toml         resolved configuration (cipg run --config reads it back)
//   runs/run_NNN.json   per-run record (exact values; what --resume reuses)
//   policies/run_NNN.json  final policy of each run (cipg render / rollout --policy)
//   raw.csv runs.csv summary.csv   tables (see write_result_tables)
//   figures/*.png|svg   per-iteration metrics with 95% intervals (if figures are requested)
//   STATUS              "complete", or what is missing
//   metrics.jsonl       live log: one JSON line per evaluated iteration (not a result; see live_metrics.h)

#include <filesystem>
#include <functional>
#include <optional>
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
  /// per job, the finished runs in run order (read back from their records), only when asked for
  /// (keep_runs); empty otherwise
  std::vector<std::vector<RunResult>> runs;
  std::vector<size_t> finished;              ///< per job, the number of finished runs held here
  size_t diverged = 0;                       ///< finished runs that diverged, over the complete jobs (every job with keep_runs)
  size_t computed = 0;                       ///< runs computed now (not read back)
  size_t reused = 0;                         ///< runs read back from earlier records
  std::vector<std::string> warnings;         ///< e.g. figures that could not be drawn
};

/// Runs every missing run of every job in one parallel pool, writing as it goes. With `resume`
/// false a job folder must be empty or absent; with `resume` true its config.toml must match.
/// An error while writing (OutputError: a full disk) marks the unfinished jobs "incomplete" and
/// propagates.
/// (prepare_jobs, run_tasks over the missing runs with store_finished_run, then finish_jobs.)
/// `keep_runs` false leaves JobsOutcome::runs empty (the counts are still there): memory is then
/// independent of the number of runs.
JobsOutcome execute_jobs(const std::vector<ExperimentJob>& jobs, const RunnerOptions& options, bool resume,
                         bool figures = true, bool keep_runs = true);

/// The job folders between prepare_jobs and finish_jobs: which runs this invocation owns, which
/// are finished, and which are still to compute. Executors other than execute_jobs (the sweep's
/// MPI driver, shards, merges) compute the tasks their own way and store each result.
struct JobsProgress {
  std::vector<std::vector<char>> done;                       ///< per job and run: 1 once its record is on disk
  std::vector<std::vector<char>> owned;                      ///< per job and run: 1 if this invocation owns it
  std::vector<RunTask> tasks;                                ///< owned runs without a record (spec points into the jobs)
  std::vector<size_t> task_job;                              ///< job index of each task
  size_t computed = 0;                                       ///< runs stored by store_finished_run
  size_t reused = 0;                                         ///< runs read back from earlier records
  std::vector<char> finished;                                ///< per job: 1 once its STATUS is final
};

/// Predicate: does this invocation own run `run` of job `job`? (Empty = owns every run.)
using RunOwnership = std::function<bool(size_t job, int run)>;

/// Creates (or, with `resume`, checks) each job folder and its config.toml, reads back the owned
/// runs that already have records, and lists the owned runs still to compute. Throws InputError
/// if a folder holds results and `resume` is false, or holds a different configuration.
/// With `resume`, a record counts only if every artefact it promises is there (its policy file
/// parses and holds the record's policy); temporaries left by a killed process are removed.
JobsProgress prepare_jobs(const std::vector<ExperimentJob>& jobs, bool resume, const RunOwnership& owned = {});

/// Writes the policy file and then the record of a finished run of job `job` (each atomically; the
/// record last, so a record on disk means its run is whole) and marks it done (the result itself is
/// not kept: finish_jobs reads the record back).
void store_finished_run(const std::vector<ExperimentJob>& jobs, size_t job, RunResult&& result,
                        JobsProgress& progress);

/// Computes progress.tasks on a pool of threads (run_tasks), storing each finished run
/// (store_finished_run) and appending every evaluated iteration to its job's live log
/// dir/metrics.jsonl (experiments/live_metrics.h); returns a warning per log that had to stop.
std::vector<std::string> compute_missing_runs(const std::vector<ExperimentJob>& jobs, JobsProgress& progress,
                                              const RunnerOptions& options);

/// Called for each finished run of a complete job, in run order, while its tables are written (the
/// run is read back from its record and dropped afterwards unless keep_runs).
using FinishedRunVisitor = std::function<void(size_t job, const RunResult& run)>;

/// Writes the tables, figures and STATUS "complete" of every job whose runs are all finished (from
/// the records read back one run at a time; `visit` sees each of them); a job whose owned runs are
/// finished but which has runs owned elsewhere (a shard) gets STATUS "partial"; any other job gets
/// STATUS "incomplete" naming the missing runs. `keep_runs` fills JobsOutcome::runs.
JobsOutcome finish_jobs(const std::vector<ExperimentJob>& jobs, JobsProgress& progress, bool figures = true,
                        bool keep_runs = true, const FinishedRunVisitor& visit = {});

/// After an error (a full disk, say) stopped the work: STATUS "incomplete", naming the missing runs
/// and the error, for every job whose STATUS is not final yet. Best effort; never throws.
void mark_jobs_failed(const std::vector<ExperimentJob>& jobs, JobsProgress& progress, const std::string& failure) noexcept;

/// After an error (a full disk, say) stopped the work of a folder that holds jobs and has its own
/// STATUS (a sweep, a reproduction): writes dir/STATUS
///   "incomplete: stopped by an error: <failure>\n<details>run the same command with --resume ...\n"
/// (`details`: what is missing, one line or more each ending in '\n', or empty), atomically or, on a
/// full disk, in place. Best effort; never throws. The caller then rethrows the error, which the
/// executable reports with exit 1 (OutputError: "cannot write '...': no space left on device").
void mark_folder_failed(const std::filesystem::path& dir, const std::string& failure,
                        const std::string& details = "") noexcept;

/// Writes the per-experiment figures of finished runs into dir/figures; returns warnings.
std::vector<std::string> write_experiment_figures(const ExperimentJob& job, const std::vector<RunResult>& runs);
/// The same from the per-iteration metrics of the non-diverged runs (ResultTables::iterations()).
std::vector<std::string> write_experiment_figures(const ExperimentJob& job,
                                                  const std::vector<std::vector<IterationMetrics>>& per_iteration);

}  // namespace cipg
