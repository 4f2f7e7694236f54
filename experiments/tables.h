#pragma once
// The tidy CSV tables of an experiment folder, the files users read: raw.csv, runs.csv and
// summary.csv.

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/experiment.h"

namespace cipg {

/// Writes raw.csv (one row per run and iteration; no timings, so it is bit-reproducible), runs.csv (one row per run: status, fault,
/// times) and summary.csv (one row per iteration: mean and 95% interval over non-diverged runs,
/// with the number of runs used and excluded) into `dir`, atomically.
void write_result_tables(const std::filesystem::path& dir, const ExperimentSpec& spec,
                         const std::vector<RunResult>& runs);

/// A number as a CSV cell: format_double, or empty if it is not finite (no run contributed).
std::string csv_number(double x);

}  // namespace cipg
