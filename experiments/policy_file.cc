#include "experiments/policy_file.h"

#include <limits>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "algorithms/gibbs_kind.h"
#include "core/error.h"
#include "core/io.h"
#include "experiments/config_file.h"
#include "experiments/result_json.h"

namespace cipg {
namespace fs = std::filesystem;
using json = nlohmann::json;

fs::path policy_file_path(const fs::path& dir, int run) { return dir / "policies" / result_json::run_file_name(run); }

void write_policy_file(const fs::path& path, const ExperimentSpec& spec, const RunResult& r) {
  json j;
  j["format"] = "cipg-policy-2";
  j["config"] = experiment_config_toml(spec);
  j["run"] = r.run;
  j["iterations"] = r.iterations.empty() ? 0 : r.iterations.back().iteration;
  j["policy"] = result_json::policy_json(r.final_policy);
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
    const std::string format = j.value("format", "");
    if (format != "cipg-policy-2" && format != "cipg-policy-1")
      throw InputError("policy file '" + path.string() + "' is not a cipg policy (format cipg-policy-2)");
    p.spec = parse_experiment_config(j.at("config").get<std::string>(), path.string() + " (embedded config)");
    p.run = result_json::bounded_int(j, "run", 0, std::numeric_limits<int>::max());
    p.iterations = result_json::bounded_int(j, "iterations", 0, std::numeric_limits<int>::max());
    if (format == "cipg-policy-1") {  // before policy kinds: the Gibbs policy's U
      p.policy.kind = kGibbsPolicyKind;
      p.policy.arrays.emplace_back("u", result_json::matrix_from(j.at("u")));
    } else {
      p.policy = result_json::policy_from(j.at("policy"));
    }
    for (const auto& [name, a] : p.policy.arrays)
      if (a.rows() == 0 || a.cols() == 0) throw std::runtime_error("empty parameter array '" + name + "'");
  } catch (const json::exception& e) {
    throw InputError("policy file '" + path.string() + "' is malformed: " + e.what());
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError("policy file '" + path.string() + "' is malformed: " + e.what());
  }
  try {  // the kind rebuilds it: an unknown kind or a size that does not fit is refused now
    const auto env = make_training_environment(p.spec);
    make_file_policy(p, env->spec());
  } catch (const InputError& e) {
    throw InputError("policy file '" + path.string() + "': " + e.what());
  }
  return p;
}

std::unique_ptr<Policy> make_file_policy(const PolicyFile& file, const EnvSpec& env) {
  if (env.id != file.spec.env)
    throw InputError("the policy was learned on '" + file.spec.env + "' and cannot drive '" + env.id + "'");
  PolicyContext context;
  context.env = &env;
  context.features = make_feature_map(file.spec.features, env);
  return make_policy(file.policy, context);
}

ActionSource policy_actions(const PolicyFile& file, const EnvSpec& env, bool greedy, uint64_t seed) {
  std::shared_ptr<const Policy> policy = make_file_policy(file, env);
  auto actor = std::make_shared<PolicyActor>(*policy, greedy, seed);
  return [policy, actor](std::span<const double> obs, int) { return (*actor)(obs); };
}

}  // namespace cipg
