#pragma once
// Reading and writing experiment results: per-run JSON records (exact, for --resume), the tidy CSV
// tables users read, the resolved configuration as TOML, and policy files.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/experiment.h"
#include "experiments/rollout.h"

namespace cipg {

/// Path of the per-run record of run `run` under an experiment folder.
std::filesystem::path run_record_path(const std::filesystem::path& dir, int run);
/// Path of the final policy of run `run` in experiment folder `dir` (policies/run_NNN.json).
std::filesystem::path policy_file_path(const std::filesystem::path& dir, int run);
/// The per-run record of `r` as JSON text (exact values; what write_run_record writes).
std::string run_record_json(const ExperimentSpec& spec, const RunResult& r);
/// Parses a per-run record of `spec`; `origin` names it in the InputError thrown when the text is
/// not a record or belongs to a different configuration.
RunResult parse_run_record(const std::string& text, const ExperimentSpec& spec, const std::string& origin);
/// Writes the per-run record atomically.
void write_run_record(const std::filesystem::path& dir, const ExperimentSpec& spec, const RunResult& r);
/// Reads a per-run record if it exists and belongs to `spec` (same resolved configuration).
std::optional<RunResult> read_run_record(const std::filesystem::path& dir, const ExperimentSpec& spec, int run);

/// Writes raw.csv (one row per run and iteration; no timings, so it is bit-reproducible), runs.csv (one row per run: status, fault,
/// times) and summary.csv (one row per iteration: mean and 95% interval over non-diverged runs,
/// with the number of runs used and excluded) into `dir`, atomically.
void write_result_tables(const std::filesystem::path& dir, const ExperimentSpec& spec,
                         const std::vector<RunResult>& runs);

/// The resolved configuration as TOML text (readable by load_experiment_config).
std::string experiment_config_toml(const ExperimentSpec& spec);
/// Reads an experiment configuration file (TOML); `overrides` (name -> text) win over the file.
/// Unknown keys, wrong types and bad values are InputErrors naming the file and key.
ExperimentSpec load_experiment_config(const std::filesystem::path& file, const ParamMap& env_overrides = {},
                                      const ParamMap& overrides = {});
/// Parses configuration text (as load_experiment_config; `origin` names it in errors).
ExperimentSpec parse_experiment_config(const std::string& text, const std::string& origin,
                                       const ParamMap& env_overrides = {}, const ParamMap& overrides = {});

/// A learned policy with what is needed to rebuild its environment and features.
struct PolicyFile {
  ExperimentSpec spec;   ///< the experiment it came from (env, backend, env_params, features)
  int run = 0;
  int iterations = 0;
  Eigen::MatrixXd u;     ///< n x m
};
/// Writes a policy file (JSON) atomically.
void write_policy_file(const std::filesystem::path& path, const ExperimentSpec& spec, const RunResult& r);
/// Reads and validates a policy file; throws InputError naming the file and what is wrong.
PolicyFile read_policy_file(const std::filesystem::path& path);
/// Parses and validates policy-file text; `origin` names it in errors.
PolicyFile parse_policy_text(const std::string& text, const std::string& origin);
/// An action source that samples (or, if greedy, maximises) the policy of `file` with `seed`.
ActionSource policy_actions(const PolicyFile& file, const EnvSpec& env, bool greedy, uint64_t seed);

}  // namespace cipg
