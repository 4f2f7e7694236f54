#include "experiments/results_io.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "core/toml_text.h"
#include "core/error.h"
#include "core/io.h"
#include "envs/registry.h"
#include "tasks/task.h"
#include "experiments/stats.h"

namespace cipg {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
double number(const json& j) { return j.is_null() ? kNaN : j.get<double>(); }

json matrix_json(const Eigen::MatrixXd& m) {
  json data = json::array();
  for (Eigen::Index c = 0; c < m.cols(); ++c)
    for (Eigen::Index r = 0; r < m.rows(); ++r) data.push_back(m(r, c));
  return {{"rows", m.rows()}, {"cols", m.cols()}, {"column_major", data}};
}

Eigen::MatrixXd matrix_from(const json& j) {
  const auto rows = j.at("rows").get<Eigen::Index>(), cols = j.at("cols").get<Eigen::Index>();
  const auto& data = j.at("column_major");
  if (rows < 0 || cols < 0 || rows > 100000 || cols > 1000 || static_cast<Eigen::Index>(data.size()) != rows * cols)
    throw std::runtime_error("matrix has inconsistent dimensions");
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows * cols; ++i) {
    m(i % rows, i / rows) = data.at(static_cast<size_t>(i)).get<double>();
    if (!std::isfinite(m(i % rows, i / rows))) throw std::runtime_error("matrix has a non-finite entry");
  }
  return m;
}

std::string csv_number(double x) { return std::isfinite(x) ? format_double(x) : ""; }

std::string toml_value(const std::string& text, ParamSpec::Kind kind) {
  if (kind == ParamSpec::Kind::kChoice) return "\"" + text + "\"";
  return text;
}

// TOML scalar -> text, checking the type against the parameter's kind.
std::string scalar_text(const toml::node& node, const std::string& key, const ParamSpec* spec,
                        const std::string& origin) {
  const bool wants_text = spec && spec->kind == ParamSpec::Kind::kChoice;
  auto wrong = [&](const char* got) {
    return InputError(origin + ": key '" + key + "' has a " + got + " value; expected " +
                      (spec ? spec->valid_values() : std::string("a number, boolean or string")));
  };
  if (auto s = node.as_string()) {
    if (spec && !wants_text) throw wrong("string");
    return s->get();
  }
  if (wants_text) throw wrong(node.is_boolean() ? "boolean" : node.is_number() ? "number" : "non-scalar");
  if (spec && spec->kind == ParamSpec::Kind::kBoolean && !node.is_boolean())
    throw wrong(node.is_number() ? "number" : "non-scalar");
  if (auto i = node.as_integer()) return std::to_string(i->get());
  if (auto f = node.as_floating_point()) {
    if (!std::isfinite(f->get())) throw InputError(origin + ": key '" + key + "' is not finite");
    return format_double(f->get());
  }
  if (auto b = node.as_boolean()) {
    if (spec && spec->kind != ParamSpec::Kind::kBoolean) throw wrong("boolean");
    return b->get() ? "true" : "false";
  }
  throw wrong("non-scalar");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
namespace {
std::string run_file_name(int run) {
  std::ostringstream name;
  name << "run_" << std::setw(3) << std::setfill('0') << run << ".json";
  return name.str();
}
}  // namespace

fs::path run_record_path(const fs::path& dir, int run) { return dir / "runs" / run_file_name(run); }

fs::path policy_file_path(const fs::path& dir, int run) { return dir / "policies" / run_file_name(run); }

std::string run_record_json(const ExperimentSpec& spec, const RunResult& r) {
  json j;
  j["format"] = "cipg-run-1";
  j["config"] = experiment_config_toml(spec);
  j["run"] = r.run;
  j["seed"] = r.seed;
  j["diverged"] = r.diverged;
  j["fault"] = r.fault_text;
  j["fault_iteration"] = r.fault.iteration;
  j["fault_sample"] = r.fault.fault.sample;
  j["fault_source"] = r.fault.source;
  j["train_cpu_seconds"] = r.train_cpu_seconds;
  j["eval_cpu_seconds"] = r.eval_cpu_seconds;
  json its = json::array();
  for (const auto& m : r.iterations) {
    its.push_back({{"iteration", m.iteration},
                   {"samples", m.samples},
                   {"mean_steps", number(m.mean_steps)},
                   {"success_rate", number(m.success_rate)},
                   {"mse_vstar", number(m.mse_vstar)},
                   {"mse_vpi", number(m.mse_vpi)},
                   {"theta_norm", number(m.theta_norm)},
                   {"u_norm", number(m.u_norm)},
                   {"train_cpu_seconds", m.train_cpu_seconds},
                   {"left_probability", m.left_probability}});
  }
  j["iterations"] = its;
  j["final_policy"] = matrix_json(r.final_policy);
  return j.dump(1) + "\n";
}

void write_run_record(const fs::path& dir, const ExperimentSpec& spec, const RunResult& r) {
  ensure_writable_directory(dir / "runs", "output folder");
  write_file_atomic(run_record_path(dir, r.run), run_record_json(spec, r));
}

std::optional<RunResult> read_run_record(const fs::path& dir, const ExperimentSpec& spec, int run) {
  const fs::path path = run_record_path(dir, run);
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  RunResult r = parse_run_record(read_file(path, "run record"), spec, "run record '" + path.string() + "'");
  if (r.run != run)
    throw InputError("run record '" + path.string() + "' holds run " + std::to_string(r.run) +
                     "; delete it to recompute that run");
  return r;
}

RunResult parse_run_record(const std::string& text, const ExperimentSpec& spec, const std::string& origin) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(origin + " is not valid JSON (" + e.what() + "); delete it to recompute that run");
  }
  if (!j.is_object() || j.value("format", "") != "cipg-run-1" || j.value("config", "") != experiment_config_toml(spec))
    throw InputError(origin +
                     " belongs to a different configuration; resume into the folder it came from, or use a new --out");
  RunResult r;
  try {
    r.run = j.at("run").get<int>();
    r.seed = j.at("seed").get<unsigned long long>();
    r.diverged = j.at("diverged").get<bool>();
    r.fault_text = j.at("fault").get<std::string>();
    r.fault.iteration = j.at("fault_iteration").get<int>();
    r.fault.fault.sample = j.at("fault_sample").get<long long>();
    r.fault.source = j.at("fault_source").get<std::string>();
    r.train_cpu_seconds = j.at("train_cpu_seconds").get<double>();
    r.eval_cpu_seconds = j.at("eval_cpu_seconds").get<double>();
    for (const auto& m : j.at("iterations")) {
      IterationMetrics it;
      it.iteration = m.at("iteration").get<int>();
      it.samples = m.at("samples").get<long long>();
      it.mean_steps = number(m.at("mean_steps"));
      it.success_rate = number(m.at("success_rate"));
      it.mse_vstar = number(m.at("mse_vstar"));
      it.mse_vpi = number(m.at("mse_vpi"));
      it.theta_norm = number(m.at("theta_norm"));
      it.u_norm = number(m.at("u_norm"));
      it.train_cpu_seconds = m.at("train_cpu_seconds").get<double>();
      it.left_probability = m.at("left_probability").get<std::vector<double>>();
      r.iterations.push_back(std::move(it));
    }
    r.final_policy = matrix_from(j.at("final_policy"));
  } catch (const json::exception& e) {
    throw InputError(origin + " is malformed (" + e.what() + "); delete it to recompute that run");
  } catch (const std::runtime_error& e) {
    throw InputError(origin + " is malformed (" + e.what() + "); delete it to recompute that run");
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
void write_result_tables(const fs::path& dir, const ExperimentSpec& spec, const std::vector<RunResult>& runs) {
  ensure_writable_directory(dir, "output folder");
  const size_t n_states = runs.empty() || runs[0].iterations.empty() ? 0 : runs[0].iterations[0].left_probability.size();
  {
    std::ostringstream raw;
    raw << "run,seed,iteration,samples,status,mean_steps,success_rate,mse_vstar,mse_vpi,theta_norm,u_norm";
    for (size_t s = 1; s <= n_states; ++s) raw << ",p_left_" << s;
    raw << '\n';
    for (const auto& r : runs)
      for (const auto& m : r.iterations) {
        raw << r.run << ',' << r.seed << ',' << m.iteration << ',' << m.samples << ',' << (r.diverged ? "diverged" : "ok")
            << ',' << csv_number(m.mean_steps) << ',' << csv_number(m.success_rate) << ',' << csv_number(m.mse_vstar)
            << ',' << csv_number(m.mse_vpi) << ',' << csv_number(m.theta_norm) << ',' << csv_number(m.u_norm);
        for (double p : m.left_probability) raw << ',' << csv_number(p);
        raw << '\n';
      }
    write_file_atomic(dir / "raw.csv", raw.str());
  }
  {
    std::ostringstream t;
    t << "run,seed,status,iterations_completed,fault_iteration,fault_source,fault,train_cpu_s,eval_cpu_s\n";
    for (const auto& r : runs)
      t << r.run << ',' << r.seed << ',' << (r.diverged ? "diverged" : "ok") << ','
        << (r.iterations.empty() ? 0 : r.iterations.back().iteration) << ','
        << (r.diverged ? std::to_string(r.fault.iteration) : "") << ',' << (r.diverged ? r.fault.source : "") << ",\""
        << r.fault_text << "\"," << format_double(r.train_cpu_seconds) << ',' << format_double(r.eval_cpu_seconds)
        << '\n';
    write_file_atomic(dir / "runs.csv", t.str());
  }
  {
    int used = 0, excluded = 0;
    for (const auto& r : runs) (r.diverged ? excluded : used)++;
    const char* metrics[] = {"mean_steps", "success_rate", "mse_vstar", "mse_vpi", "theta_norm", "u_norm"};
    std::ostringstream s;
    s << "iteration,samples,runs_used,runs_excluded";
    for (const char* m : metrics) s << ',' << m << "_mean," << m << "_lo," << m << "_hi";
    for (size_t st = 1; st <= n_states; ++st) s << ",p_left_" << st << "_mean";
    s << '\n';
    for (int it = 0; it <= spec.iterations; ++it) {
      std::vector<std::vector<double>> values(6);
      std::vector<std::vector<double>> left(n_states);
      // a row for every iteration, even when every run diverged (the counts say so)
      const long long samples = static_cast<long long>(it) * spec.algorithm_params.samples_per_iteration;
      for (const auto& r : runs) {
        if (r.diverged || it >= static_cast<int>(r.iterations.size())) continue;
        const IterationMetrics& m = r.iterations[static_cast<size_t>(it)];
        const double v[] = {m.mean_steps, m.success_rate, m.mse_vstar, m.mse_vpi, m.theta_norm, m.u_norm};
        for (int k = 0; k < 6; ++k) values[static_cast<size_t>(k)].push_back(v[k]);
        for (size_t st = 0; st < n_states && st < m.left_probability.size(); ++st) left[st].push_back(m.left_probability[st]);
      }
      s << it << ',' << samples << ',' << used << ',' << excluded;
      for (const auto& v : values) {
        const MeanInterval mi = mean_interval(v);
        s << ',' << csv_number(mi.mean) << ',' << csv_number(mi.low) << ',' << csv_number(mi.high);
      }
      for (const auto& v : left) s << ',' << csv_number(mean_interval(v).mean);
      s << '\n';
    }
    write_file_atomic(dir / "summary.csv", s.str());
  }
}

// ---------------------------------------------------------------------------------------------
std::string experiment_config_toml(const ExperimentSpec& spec) {
  std::ostringstream out;
  out << "# cipg experiment configuration (resolved: every parameter with its value)\n";
  out << "env = \"" << spec.env << "\"\nbackend = \"" << spec.backend << "\"\nalgorithm = \"" << spec.algorithm << "\"\n";
  ExperimentSpec copy = spec;
  ParamList list;
  copy.bind(list);
  const auto specs = list.specs();
  size_t i = 0;
  for (const auto& [name, value] : list.ordered_values()) out << name << " = " << toml_value(value, specs[i++].kind) << '\n';
  out << "\n[env_params]\n";
  const EnvironmentEntry& entry = find_environment(spec.env, spec.backend);
  const auto env_specs = entry.params();
  for (const auto& [name, value] : entry.resolve(spec.env_params)) {
    ParamSpec::Kind kind = ParamSpec::Kind::kReal;
    for (const auto& ps : env_specs)
      if (ps.name == name) kind = ps.kind;
    out << name << " = " << toml_value(value, kind) << '\n';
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

  // parameter kinds for type checking
  const auto env_specs = find_environment(env, backend).params();
  ExperimentSpec probe;
  probe.features = find_task(env).features;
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
      }
      continue;
    }
    const ParamSpec* s = find_spec(param_specs, key);
    if (!s)
      throw InputError(origin + ": unknown key '" + key + "'; valid keys: env, backend, algorithm, [env_params], " +
                       probe_list.names());
    params[key] = scalar_text(node, key, s, origin);
  }
  for (const auto& [k, v] : env_overrides) env_params[k] = v;
  for (const auto& [k, v] : overrides) params[k] = v;
  return make_experiment(env, backend, algorithm, env_params, params);
}

ExperimentSpec load_experiment_config(const fs::path& file, const ParamMap& env_overrides, const ParamMap& overrides) {
  return parse_experiment_config(read_file(file, "config file"), file.string(), env_overrides, overrides);
}

// ---------------------------------------------------------------------------------------------
void write_policy_file(const fs::path& path, const ExperimentSpec& spec, const RunResult& r) {
  json j;
  j["format"] = "cipg-policy-1";
  j["config"] = experiment_config_toml(spec);
  j["run"] = r.run;
  j["iterations"] = r.iterations.empty() ? 0 : r.iterations.back().iteration;
  j["u"] = matrix_json(r.final_policy);
  write_file_atomic(path, j.dump(1) + "\n");
}

PolicyFile read_policy_file(const fs::path& path) { return parse_policy_text(read_file(path, "policy file"), path.string()); }

PolicyFile parse_policy_text(const std::string& text, const std::string& origin) {
  const fs::path path(origin);
  PolicyFile p;
  try {
    const json j = json::parse(text);
    if (j.value("format", "") != "cipg-policy-1")
      throw InputError("policy file '" + path.string() + "' is not a cipg policy (format cipg-policy-1)");
    p.spec = parse_experiment_config(j.at("config").get<std::string>(), path.string() + " (embedded config)");
    p.run = j.at("run").get<int>();
    p.iterations = j.at("iterations").get<int>();
    p.u = matrix_from(j.at("u"));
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
