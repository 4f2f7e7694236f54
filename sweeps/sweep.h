#pragma once
// Sweeps: one experiment configuration varied along axes, each combination (a cell) being an
// ordinary experiment with its own folder, exactly what `cipg run --config <cell>/config.toml`
// computes. The sweep file is a `cipg run` TOML configuration (the base) plus a [sweep] section:
//
//   env = "chain"                        # the base experiment, as for cipg run
//   algorithm = "cipg-rrc"
//   runs = 5
//   seed = 7                             # parent of every cell's seed
//   [sweep.grid]                         # every combination of these values
//   algorithm = ["cipg-rrc", "c-pg"]
//   critic_xi = [1e-4, 1e-3]
//   "env_params.reward_timing" = ["entered", "left"]
//   [sweep.random]                       # `samples` seeded draws, crossed with the grid
//   samples = 8
//   seed = 3
//   [sweep.random.uniform]
//   beta0 = [0.01, 1.0]
//   [sweep.random.log_uniform]
//   beta_c = [10, 1000]
//
// Axes are ordered as written; cells enumerate the grid with the first axis slowest and the
// random samples fastest. A cell's identity is its axis values as resolved text, sorted by axis
// name ("algorithm=c-pg;critic_xi=0.001"); its master seed is derive_seed(sweep seed, hash of the
// identity), unless `seed` itself is an axis, whose values are then used as they are. A cell's
// results therefore depend only on the base configuration and its own values: not on the other
// cells, the order of the axes, the number of threads, ranks or shards.
//
// Output folder:
//   sweep.toml         the sweep file as given (resume and merge read it back)
//   cells.csv          one row per cell: index, folder, seed, axis values, runs
//   summary.csv        tidy: one row per cell and metric, final-iteration and iteration-averaged
//                      mean with 95% intervals over the cell's runs (written when all cells are done)
//   figures/<metric>-vs-<axis>.png|svg   final-iteration metric against each axis
//   cell_NNN/          an ordinary experiment folder (see jobs.h)
//   SHARD              "i/N" in the folder of one shard (--shard)
//   STATUS             complete, shard complete, or what is missing
//   .lock              held (flock) by the process writing the folder

#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "core/output_folder.h"
#include "core/params.h"
#include "experiments/experiment.h"
#include "experiments/jobs.h"
#include "experiments/runner.h"
#include "experiments/stats.h"

namespace cipg {

/// One varied parameter of a sweep.
struct SweepAxis {
  enum class Kind { kGrid, kUniform, kLogUniform };
  std::string name;  ///< "critic_xi", "algorithm", "env_params.noise_amplitude"
  std::string key;   ///< where the file gives it, for messages: "sweep.grid.critic_xi"
  Kind kind = Kind::kGrid;
  ParamSpec::Kind value_kind = ParamSpec::Kind::kReal;  ///< env, backend and algorithm are kChoice
  std::vector<std::string> values;  ///< grid: the values as canonical text, in the file's order
  double low = 0, high = 0;         ///< random: the inclusive range

  /// True if the values are numbers (real or integer), so they can be plotted on a numeric x axis.
  bool numeric() const;
};

/// One cell: an ordinary experiment.
struct SweepCell {
  int index = 0;
  std::string folder;               ///< "cell_007", relative to the sweep's output folder
  std::vector<std::string> values;  ///< per axis (SweepPlan::axes order), the resolved value as text
  std::string identity;             ///< "name=value;..." sorted by axis name
  ExperimentSpec spec;              ///< the resolved experiment, its seed included
};

/// A parsed sweep file.
struct SweepPlan {
  std::string origin;               ///< the file name, for messages
  std::string text;                 ///< the file's text (written as sweep.toml)
  unsigned long long seed = 1;      ///< the base configuration's seed, parent of the cells' seeds
  int random_samples = 0;           ///< draws of the random axes (0 = no random axes)
  unsigned long long random_seed = 0;
  std::vector<SweepAxis> axes;      ///< grid axes, then random axes, each group in the file's order
  std::vector<SweepCell> cells;
  std::vector<size_t> first_unit;   ///< per cell, the global index of its run 0 (cells x runs, cell-major)

  /// Total runs over all cells.
  size_t total_runs() const;
};

/// Parses a sweep file's text; `origin` names it in errors. Every cell is resolved (paper defaults,
/// then the base values, then the cell's values), so a bad value is reported before anything runs.
/// Throws InputError naming the file, the key and what is valid, and Interrupted (core/interrupt.h)
/// when SIGINT or SIGTERM arrives while the cells are resolved (polled before every cell).
SweepPlan parse_sweep(const std::string& text, const std::string& origin);
/// Reads and parses a sweep file.
SweepPlan load_sweep(const std::filesystem::path& file);

/// Master seed of the cell with `identity` in a sweep whose base seed is `sweep_seed`.
unsigned long long sweep_cell_seed(unsigned long long sweep_seed, const std::string& identity);

/// A deterministic slice of a sweep's runs: global run index u (cell-major) with u mod count == index.
struct SweepShard {
  int index = 0;
  int count = 1;
  bool enabled = false;  ///< false: not sharded (owns every run)

  /// True if this shard owns run `run` of cell `cell` of `plan`.
  bool owns(const SweepPlan& plan, size_t cell, int run) const;
  /// "i/N".
  std::string text() const;
};
/// Parses "i/N" (0 <= i < N); throws InputError naming `option`.
SweepShard parse_shard(const std::string& text, const std::string& option = "--shard");

/// How to execute a sweep.
struct SweepOptions {
  RunnerOptions runner;  ///< threads (0 = all cores), progress line
  bool resume = false;   ///< finish an interrupted sweep in the same folder
  bool figures = true;   ///< per-cell and sweep figures (gnuplot)
  SweepShard shard;
};

/// What a sweep (or one shard, or a merge) produced.
struct SweepOutcome {
  bool complete = false;  ///< every owned run finished (for a shard: its slice)
  size_t cells = 0, cells_complete = 0;
  size_t runs = 0;                      ///< runs owned by this invocation
  size_t computed = 0, reused = 0;
  std::vector<std::string> warnings;
};

/// The experiment jobs (one per cell) of `plan` under `out`.
std::vector<ExperimentJob> sweep_jobs(const SweepPlan& plan, const std::filesystem::path& out);

/// Exclusive use of a sweep output folder (core/output_folder.h: an flock on OUT/.lock, shared
/// with `run` and `reproduce`).
using SweepFolderLock = FolderLock;

/// Creates the sweep folder (sweep.toml, cells.csv, SHARD) or, with `resume`, checks that it holds
/// the same cells and shard, and locks it for the caller. Throws InputError if it holds results
/// and `resume` is false, or another process is writing into it.
[[nodiscard]] SweepFolderLock prepare_sweep_folder(const SweepPlan& plan, const std::filesystem::path& out, bool resume,
                                                   const SweepShard& shard);

/// Finishes the cells (finish_jobs), then writes summary.csv and the figures when every cell is
/// complete, and STATUS. On an error (a full disk) the sweep's STATUS says "incomplete" with the
/// reason, and the error propagates.
SweepOutcome finish_sweep(const SweepPlan& plan, const std::filesystem::path& out,
                          const std::vector<ExperimentJob>& jobs, JobsProgress& progress, const SweepOptions& options);

/// After `error` stopped the work of a prepared sweep (a full disk while storing a run): marks every
/// unfinished cell and the sweep's STATUS "incomplete" with the error's message and what is missing
/// (mark_jobs_failed, mark_folder_failed), then rethrows `error`. finish_sweep does the same for
/// errors of its own.
[[noreturn]] void fail_sweep(const SweepPlan& plan, const std::filesystem::path& out,
                             const std::vector<ExperimentJob>& jobs, JobsProgress& progress,
                             const std::exception_ptr& error);

/// Runs the sweep (or its shard) on local threads into `out`.
SweepOutcome run_sweep(const SweepPlan& plan, const std::filesystem::path& out, const SweepOptions& options);

/// Combines sweep folders holding parts of the same sweep (shards, or interrupted runs) into `out`,
/// which must be empty or absent, giving the layout of an unsharded sweep. Throws InputError if
/// the parts belong to different sweeps or some run is in none of them (naming the runs).
SweepOutcome merge_sweep_parts(const std::filesystem::path& out, const std::vector<std::filesystem::path>& parts,
                               bool figures = true);

/// The text of cells.csv (and of `cipg sweep --list-cells`): one row per cell (index, folder, seed,
/// axis values, runs); a `seed` or `runs` axis is not repeated beside the seed and runs columns.
std::string sweep_cells_csv(const SweepPlan& plan);
/// Writes cells.csv (sweep_cells_csv).
void write_sweep_cells(const SweepPlan& plan, const std::filesystem::path& out);
/// What summary.csv and the sweep figures show of one complete cell: per metric of its task, the
/// final-iteration and iteration-averaged means with 95% intervals over its non-diverged runs.
struct SweepCellStats {
  struct Metric {
    std::string name;  ///< MetricInfo::name
    int used = 0, excluded = 0;
    MeanInterval final_value, average;
  };
  std::vector<Metric> metrics;  ///< the cell's task metrics, in the task's order
  double train_cpu_seconds = 0, eval_cpu_seconds = 0;
  /// The metric called `name`, or null if the cell's task has none.
  const Metric* find(const std::string& name) const;
};

/// Accumulates one cell's SweepCellStats run by run (in run order), keeping two numbers per run
/// and metric instead of the runs.
class SweepCellAccumulator {
 public:
  explicit SweepCellAccumulator(const ExperimentSpec& spec);
  void add(const RunResult& run);
  SweepCellStats finish() const;

 private:
  struct PerMetric {
    std::string name;
    double IterationMetrics::*field;
    int used, excluded;
    std::vector<double> finals, averages;
  };
  ExperimentSpec spec_;
  std::vector<PerMetric> metrics_;
  double train_ = 0, eval_ = 0;
};

/// Writes the tidy summary.csv of complete cells (`cells[c]` = the statistics of cell c).
void write_sweep_summary(const SweepPlan& plan, const std::filesystem::path& out, const std::vector<SweepCellStats>& cells);
/// Draws each metric's final-iteration value against each axis into out/figures; returns warnings.
std::vector<std::string> write_sweep_figures(const SweepPlan& plan, const std::filesystem::path& out,
                                             const std::vector<SweepCellStats>& cells);

}  // namespace cipg
