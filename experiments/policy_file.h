#pragma once
// Policy files (policies/run_NNN.json): a learned policy with the configuration that rebuilds its
// environment and features, read by `cipg render` and `cipg rollout`.

#include <cstdint>
#include <filesystem>
#include <string>

#include <Eigen/Dense>

#include "experiments/experiment.h"
#include "experiments/rollout.h"

namespace cipg {

/// Path of the final policy of run `run` in experiment folder `dir` (policies/run_NNN.json).
std::filesystem::path policy_file_path(const std::filesystem::path& dir, int run);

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
