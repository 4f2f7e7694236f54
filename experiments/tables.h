#pragma once
// The tidy CSV tables of an experiment folder, the files users read: raw.csv, runs.csv and
// summary.csv.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "experiments/experiment.h"

namespace cipg {

class AtomicFile;

/// The tables of one experiment written run by run, in run order, so that no run needs to be held
/// once it is added: the raw.csv and runs.csv rows go straight to their temporary files, and only
/// the per-iteration metrics of the runs summary.csv averages are kept (a few scalars per run and
/// iteration). commit() writes summary.csv and moves the three files into place. The bytes are
/// exactly those of write_result_tables on the same runs.
class ResultTables {
 public:
  /// Opens the three temporary files in `dir` (created if missing).
  ResultTables(const std::filesystem::path& dir, const ExperimentSpec& spec);
  ~ResultTables();
  ResultTables(const ResultTables&) = delete;
  ResultTables& operator=(const ResultTables&) = delete;

  /// Adds the next run (runs in increasing run order).
  void add(const RunResult& r);
  /// Writes summary.csv and commits the three files; throws OutputError if a write failed.
  void commit();
  /// Per iteration 0..spec.iterations, the metrics of the non-diverged runs that reached it, in run
  /// order (what the summary and the per-experiment figures average).
  const std::vector<std::vector<IterationMetrics>>& iterations() const { return per_iteration_; }

 private:
  void start(size_t n_states);

  std::filesystem::path dir_;
  const ExperimentSpec& spec_;
  std::unique_ptr<AtomicFile> raw_, runs_;
  bool started_ = false;
  size_t n_states_ = 0;
  int used_ = 0, excluded_ = 0;
  std::vector<std::vector<IterationMetrics>> per_iteration_;
};

/// Writes raw.csv (one row per run and iteration; no timings, so it is bit-reproducible), runs.csv (one row per run: status, fault,
/// times) and summary.csv (one row per iteration: mean and 95% interval over non-diverged runs,
/// with the number of runs used and excluded) into `dir`, atomically (ResultTables over `runs`).
void write_result_tables(const std::filesystem::path& dir, const ExperimentSpec& spec,
                         const std::vector<RunResult>& runs);

/// A number as a CSV cell: format_double, or empty if it is not finite (no run contributed).
std::string csv_number(double x);

/// The cells of one line of these tables (no quoting: their cells hold no commas); a trailing
/// comma gives a last empty cell.
std::vector<std::string> split_csv_line(const std::string& line);

}  // namespace cipg
