#include "experiments/policy_file.h"

#include <limits>
#include <memory>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/io.h"
#include "envs/registry.h"
#include "tasks/task.h"
#include "experiments/config_file.h"
#include "experiments/result_json.h"

namespace cipg {
namespace fs = std::filesystem;
using json = nlohmann::json;

fs::path policy_file_path(const fs::path& dir, int run) { return dir / "policies" / result_json::run_file_name(run); }

void write_policy_file(const fs::path& path, const ExperimentSpec& spec, const RunResult& r) {
  json j;
  j["format"] = "cipg-policy-1";
  j["config"] = experiment_config_toml(spec);
  j["run"] = r.run;
  j["iterations"] = r.iterations.empty() ? 0 : r.iterations.back().iteration;
  j["u"] = result_json::matrix_json(r.final_policy);
  write_file_atomic(path, j.dump(1) + "\n");
}

PolicyFile read_policy_file(const fs::path& path) {
  return parse_policy_text(read_input_file(path, "policy file"), path.string());
}

PolicyFile parse_policy_text(const std::string& text, const std::string& origin) {
  const fs::path path(origin);
  if (text.size() > kMaxInputFileBytes)
    throw InputError("policy file '" + path.string() + "' is larger than 16 MiB, the limit for a policy file");
  if (const std::string nesting = result_json::nesting_error(text); !nesting.empty())
    throw InputError("policy file '" + path.string() + "' is malformed: " + nesting);
  PolicyFile p;
  try {
    const json j = json::parse(text);
    if (j.value("format", "") != "cipg-policy-1")
      throw InputError("policy file '" + path.string() + "' is not a cipg policy (format cipg-policy-1)");
    p.spec = parse_experiment_config(j.at("config").get<std::string>(), path.string() + " (embedded config)");
    p.run = result_json::bounded_int(j, "run", 0, std::numeric_limits<int>::max());
    p.iterations = result_json::bounded_int(j, "iterations", 0, std::numeric_limits<int>::max());
    p.u = result_json::matrix_from(j.at("u"));
    if (p.u.rows() == 0 || p.u.cols() == 0) throw std::runtime_error("empty parameter matrix");
  } catch (const json::exception& e) {
    throw InputError("policy file '" + path.string() + "' is malformed: " + e.what());
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError("policy file '" + path.string() + "' is malformed: " + e.what());
  }
  auto env = make_environment(p.spec.env, p.spec.backend, p.spec.env_params);
  const auto features = make_feature_map(p.spec.features, env->spec());
  if (p.u.rows() != features->dim() || p.u.cols() != env->spec().num_actions())
    throw InputError("policy file '" + path.string() + "' has a " + std::to_string(p.u.rows()) + " x " +
                     std::to_string(p.u.cols()) + " parameter matrix; " + p.spec.env + " needs " +
                     std::to_string(features->dim()) + " x " + std::to_string(env->spec().num_actions()));
  return p;
}

ActionSource policy_actions(const PolicyFile& file, const EnvSpec& env, bool greedy, uint64_t seed) {
  if (env.id != file.spec.env)
    throw InputError("the policy was learned on '" + file.spec.env + "' and cannot drive '" + env.id + "'");
  std::shared_ptr<FeatureMap> features = make_feature_map(file.spec.features, env);
  GibbsPolicy policy(features->dim(), env.num_actions());
  policy.parameters() = file.u;
  auto state = std::make_shared<std::tuple<GibbsPolicy, Eigen::VectorXd, Eigen::VectorXd, Rng>>(
      policy, Eigen::VectorXd(features->dim()), Eigen::VectorXd(env.num_actions()), Rng(seed));
  return [features, state, greedy](std::span<const double> obs, int) {
    auto& [pi, phi, probs, rng] = *state;
    features->compute(obs, phi);
    if (greedy) return pi.greedy(phi);
    pi.probabilities(phi, probs);
    return GibbsPolicy::sample(probs, rng);
  };
}

}  // namespace cipg
