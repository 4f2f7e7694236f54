#include "experiments/config_file.h"

#include <fstream>
#include <sstream>
#include <vector>

#include <toml++/toml.h>

#include "core/error.h"
#include "core/io.h"
#include "core/toml_text.h"
#include "envs/registry.h"
#include "tasks/task.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

// TOML scalar -> text, checking the type against the parameter's kind (any scalar without a spec).
std::string scalar_text(const toml::node& node, const std::string& key, const ParamSpec* spec,
                        const std::string& origin) {
  const TomlParamText value =
      toml_param_text(node, spec ? std::optional(spec->kind) : std::nullopt, spec && spec->unsigned64);
  if (value.fit == TomlParamText::Fit::kNotFinite) throw InputError(origin + ": key '" + key + "' is not finite");
  if (value.fit == TomlParamText::Fit::kWrongType) {
    const char* got = node.is_string() ? "string" : node.is_boolean() ? "boolean" : node.is_number() ? "number" : "non-scalar";
    throw InputError(origin + ": key '" + key + "' has a " + got + " value; expected " +
                     (spec ? spec->valid_values() : std::string("a number, boolean or string")));
  }
  return value.text;
}

}  // namespace

std::string experiment_config_toml(const ExperimentSpec& spec) {
  std::ostringstream out;
  out << "# cipg experiment configuration (resolved: every parameter with its value)\n";
  ParamSpec name_spec;
  name_spec.kind = ParamSpec::Kind::kChoice;
  out << "env = " << toml_param_value(spec.env, name_spec) << "\nbackend = " << toml_param_value(spec.backend, name_spec)
      << "\nalgorithm = " << toml_param_value(spec.algorithm, name_spec) << '\n';
  ExperimentSpec copy = spec;
  ParamList list;
  copy.bind(list);
  const auto specs = list.specs();
  size_t i = 0;
  for (const auto& [name, value] : list.ordered_values()) out << name << " = " << toml_param_value(value, specs[i++]) << '\n';
  out << "\n[env_params]\n";
  const EnvironmentEntry& entry = spec.environment();
  const auto env_specs = entry.params();
  for (const auto& [name, value] : entry.resolve(spec.env_params)) {
    ParamSpec ps;  // a real unless the environment says otherwise
    for (const auto& s : env_specs)
      if (s.name == name) ps = s;
    out << name << " = " << toml_param_value(value, ps) << '\n';
  }
  return out.str();
}

ExperimentSpec parse_experiment_config(const std::string& text, const std::string& origin,
                                       const ParamMap& env_overrides, const ParamMap& overrides) {
  const toml::table table = parse_toml_text(text, origin);
  auto text_of = [&](const char* key, const std::string& fallback) -> std::string {
    const toml::node* node = table.get(key);
    if (!node) return fallback;
    if (!node->is_string()) throw InputError(origin + ": key '" + std::string(key) + "' must be a string");
    return node->as_string()->get();
  };
  const std::string env = text_of("env", "");
  if (env.empty()) throw InputError(origin + ": key 'env' is required (one of: " + join_names(environment_ids()) + ")");
  const std::string backend = text_of("backend", "analytic");
  const std::string algorithm = text_of("algorithm", "");
  if (algorithm.empty())
    throw InputError(origin + ": key 'algorithm' is required (one of: " + join_names(algorithm_names()) + ")");

  // parameter kinds for type checking: the names are resolved here, once
  const ExperimentEntries entries = resolve_experiment(env, backend, algorithm);
  const auto env_specs = entries.environment->params();
  ExperimentSpec probe = default_experiment(entries);
  ParamList probe_list;
  probe.bind(probe_list);
  const auto param_specs = probe_list.specs();
  auto find_spec = [](const std::vector<ParamSpec>& specs, const std::string& key) -> const ParamSpec* {
    for (const auto& s : specs)
      if (s.name == key) return &s;
    return nullptr;
  };

  ParamMap params, env_params;
  for (const auto& [k, node] : table) {
    const std::string key(k.str());
    if (key == "env" || key == "backend" || key == "algorithm") continue;
    if (key == "env_params") {
      const toml::table* t = node.as_table();
      if (!t) throw InputError(origin + ": 'env_params' must be a table ([env_params])");
      for (const auto& [ek, enode] : *t) {
        const std::string ekey(ek.str());
        const ParamSpec* s = find_spec(env_specs, ekey);
        if (!s) {
          std::string valid;
          for (const auto& es : env_specs) valid += (valid.empty() ? "" : ", ") + es.name;
          throw InputError(origin + ": unknown key 'env_params." + ekey + "'; valid " + env + " parameters: " + valid);
        }
        env_params[ekey] = scalar_text(enode, "env_params." + ekey, s, origin);
        try {
          (void)entries.environment->resolve({{ekey, env_params[ekey]}});
        } catch (const InputError& e) {
          throw InputError(origin + ": env_params." + ekey + ": " + e.what());
        }
      }
      continue;
    }
    const ParamSpec* s = find_spec(param_specs, key);
    if (!s)
      throw InputError(origin + ": unknown key '" + key + "'; valid keys (algorithm " + algorithm +
                       "): env, backend, algorithm, [env_params], " + probe_list.names());
    params[key] = scalar_text(node, key, s, origin);
    probe_list.set(key, params[key], origin);  // a bad value names the file
  }
  const bool from_file_only = env_overrides.empty() && overrides.empty();
  for (const auto& [k, v] : env_overrides) env_params[k] = v;
  for (const auto& [k, v] : overrides) params[k] = v;
  try {
    return make_experiment(entries, env_params, params);
  } catch (const InputError& e) {
    // what the file alone says wrong (a combination of values) names the file
    const std::string msg = e.what();
    if (!from_file_only || msg.rfind(origin, 0) == 0) throw;
    throw InputError(origin + ": " + msg);
  }
}

std::string read_input_file(const fs::path& path, const std::string& what, std::uintmax_t max_bytes) {
  return read_bounded(path, what, max_bytes, /*regular_only=*/false);  // core/io.h: bounded, errno named
}

ExperimentSpec load_experiment_protocol(const fs::path& file) {
  const std::string origin = file.string();
  const toml::table table = parse_toml_text(read_input_file(file, "config file"), origin);
  auto text_of = [&](const char* key, const std::string& fallback) {
    const toml::node* node = table.get(key);
    return node && node->is_string() ? node->as_string()->get() : fallback;
  };
  ExperimentEntries entries;
  entries.environment = &find_environment(text_of("env", ""), text_of("backend", "analytic"));
  entries.task = &find_task(entries.environment->id);
  ExperimentSpec spec = default_experiment(entries);
  spec.algorithm = text_of("algorithm", "");
  require_input(!spec.algorithm.empty(), origin + ": key 'algorithm' is required");
  ParamList list;
  spec.bind(list);
  const auto specs = list.specs();
  for (const auto& [k, node] : table) {
    const std::string key(k.str());
    if (key == "env_params") {
      if (const toml::table* t = node.as_table())
        for (const auto& [ek, enode] : *t) spec.env_params[std::string(ek.str())] = scalar_text(enode, std::string(ek.str()), nullptr, origin);
      continue;
    }
    for (const auto& s : specs)
      if (s.name == key) list.set(key, scalar_text(node, key, &s, origin), origin);  // others: the algorithm's own
  }
  entries.environment->resolve(spec.env_params);  // validates them
  return spec;
}

ExperimentSpec load_experiment_config(const fs::path& file, const ParamMap& env_overrides, const ParamMap& overrides) {
  return parse_experiment_config(read_input_file(file, "config file"), file.string(), env_overrides, overrides);
}

}  // namespace cipg
