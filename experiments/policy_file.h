#pragma once
// Policy files (policies/run_NNN.json): a learned policy (any registered policy kind,
// algorithms/policy_kind.h) with the configuration that rebuilds its environment and features,
// read by `cipg render` and `cipg rollout`.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "algorithms/policy_kind.h"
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
  PolicyData policy;     ///< its kind and parameters
};
/// Writes a policy file (JSON, format cipg-policy-2) atomically.
void write_policy_file(const std::filesystem::path& path, const ExperimentSpec& spec, const RunResult& r);
/// Reads and validates a policy file (cipg-policy-2, or cipg-policy-1: a Gibbs policy's U); the
/// policy is rebuilt through its kind, so a kind that is not registered, or parameters that do not
/// fit the environment, are InputErrors naming the file and what is wrong.
PolicyFile read_policy_file(const std::filesystem::path& path);
/// Parses and validates policy-file text; `origin` names it in errors.
PolicyFile parse_policy_text(const std::string& text, const std::string& origin);
/// The policy of `file` for an environment of `env` (its id must be the file's), through its kind.
std::unique_ptr<Policy> make_file_policy(const PolicyFile& file, const EnvSpec& env);
/// An action source that samples (or, if greedy, takes the mode of) the policy of `file` with `seed`.
ActionSource policy_actions(const PolicyFile& file, const EnvSpec& env, bool greedy, uint64_t seed);

}  // namespace cipg
