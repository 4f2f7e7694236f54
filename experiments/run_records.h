#pragma once
// Per-run JSON records (runs/run_NNN.json): every value of a finished run, exact, with the resolved
// configuration it belongs to, so --resume and `cipg sweep merge` reuse a run only for the same
// experiment.

#include <filesystem>
#include <optional>
#include <string>

#include "experiments/experiment.h"

namespace cipg {

/// Path of the per-run record of run `run` under an experiment folder.
std::filesystem::path run_record_path(const std::filesystem::path& dir, int run);
/// The per-run record of `r` as JSON text (exact values; what write_run_record writes).
std::string run_record_json(const ExperimentSpec& spec, const RunResult& r);
/// Parses a per-run record of `spec`; `origin` names it in the InputError thrown when the text is
/// not a record or belongs to a different configuration.
RunResult parse_run_record(const std::string& text, const ExperimentSpec& spec, const std::string& origin);
/// The same, with `config` = experiment_config_toml(spec) computed once by the caller (reading back
/// many records of one experiment).
RunResult parse_run_record(const std::string& text, const ExperimentSpec& spec, const std::string& config,
                           const std::string& origin);
/// Writes the per-run record atomically.
void write_run_record(const std::filesystem::path& dir, const ExperimentSpec& spec, const RunResult& r);
/// Reads a per-run record if it exists and belongs to `spec` (same resolved configuration).
std::optional<RunResult> read_run_record(const std::filesystem::path& dir, const ExperimentSpec& spec, int run);
/// The same, with `config` = experiment_config_toml(spec) computed once by the caller.
std::optional<RunResult> read_run_record(const std::filesystem::path& dir, const ExperimentSpec& spec, int run,
                                         const std::string& config);

}  // namespace cipg
