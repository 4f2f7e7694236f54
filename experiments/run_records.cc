#include "experiments/run_records.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/io.h"
#include "algorithms/gibbs_kind.h"
#include "core/version.h"
#include "experiments/config_file.h"
#include "experiments/result_json.h"

namespace cipg {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A metric as JSON: null when it is not finite (no evaluation, or undefined for the task).
json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
double number(const json& j) { return j.is_null() ? kNaN : j.get<double>(); }

// The largest record `spec` can produce: 16 MiB for the configuration, the final policy and the
// run's scalars, plus 512 KiB per iteration (its metrics and up to 10000 chain-state probabilities
// at 25 bytes each take at most ~260 KiB).
std::uintmax_t max_record_bytes(const ExperimentSpec& spec) {
  return kMaxInputFileBytes + (static_cast<std::uintmax_t>(std::max(spec.iterations, 0)) + 1) * (std::uintmax_t{512} << 10);
}

}  // namespace

fs::path run_record_path(const fs::path& dir, int run) { return dir / "runs" / result_json::run_file_name(run); }

std::string run_record_json(const ExperimentSpec& spec, const RunResult& r) {
  json j;
  j["format"] = "cipg-run-2";
  j["cipg_version"] = version();  // the code that computed the run (not read back: a run's identity is its config)
  j["git_commit"] = git_commit();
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
                   {"mean_return", number(m.mean_return)},
                   {"mse_vstar", number(m.mse_vstar)},
                   {"mse_vpi", number(m.mse_vpi)},
                   {"theta_norm", number(m.theta_norm)},
                   {"u_norm", number(m.u_norm)},
                   {"train_cpu_seconds", m.train_cpu_seconds},
                   {"left_probability", m.left_probability}});
  }
  j["iterations"] = its;
  j["final_policy"] = result_json::policy_json(r.final_policy);
  return j.dump(1) + "\n";
}

void write_run_record(const fs::path& dir, const ExperimentSpec& spec, const RunResult& r) {
  ensure_writable_directory(dir / "runs", "output folder");
  write_file_atomic(run_record_path(dir, r.run), run_record_json(spec, r));
}

std::optional<RunResult> read_run_record(const fs::path& dir, const ExperimentSpec& spec, int run) {
  return read_run_record(dir, spec, run, experiment_config_toml(spec));
}

std::optional<RunResult> read_run_record(const fs::path& dir, const ExperimentSpec& spec, int run,
                                         const std::string& config) {
  const fs::path path = run_record_path(dir, run);
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  RunResult r = parse_run_record(read_file(path, "run record", max_record_bytes(spec)), spec, config,
                                 "run record '" + path.string() + "'");
  if (r.run != run)
    throw InputError("run record '" + path.string() + "' holds run " + std::to_string(r.run) +
                     "; delete it to recompute that run");
  return r;
}

RunResult parse_run_record(const std::string& text, const ExperimentSpec& spec, const std::string& origin) {
  return parse_run_record(text, spec, experiment_config_toml(spec), origin);
}

RunResult parse_run_record(const std::string& text, const ExperimentSpec& spec, const std::string& config,
                           const std::string& origin) {
  if (text.size() > max_record_bytes(spec))
    throw InputError(origin + " is larger than " + std::to_string(max_record_bytes(spec) >> 20) +
                     " MiB, more than a record of this configuration can hold; delete it to recompute that run");
  if (const std::string nesting = result_json::nesting_error(text); !nesting.empty())
    throw InputError(origin + " is malformed (" + nesting + "); delete it to recompute that run");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(origin + " is not valid JSON (" + e.what() + "); delete it to recompute that run");
  }
  // cipg-run-1 (before policy kinds) held the Gibbs policy's U as final_policy
  const std::string format = j.is_object() ? j.value("format", "") : "";
  if ((format != "cipg-run-2" && format != "cipg-run-1") || j.value("config", "") != config)
    throw InputError(origin +
                     " belongs to a different configuration; resume into the folder it came from, or use a new --out");
  RunResult r;
  try {
    r.run = result_json::bounded_int(j, "run", 0, std::numeric_limits<int>::max());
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
      it.mean_return = m.contains("mean_return") ? number(m.at("mean_return")) : kNaN;  // absent before the metric
      it.mse_vstar = number(m.at("mse_vstar"));
      it.mse_vpi = number(m.at("mse_vpi"));
      it.theta_norm = number(m.at("theta_norm"));
      it.u_norm = number(m.at("u_norm"));
      it.train_cpu_seconds = m.at("train_cpu_seconds").get<double>();
      const json& left = m.at("left_probability");
      if (!left.is_array()) throw std::runtime_error("left_probability is not an array");
      for (const auto& x : left) it.left_probability.push_back(number(x));  // null: not finite
      r.iterations.push_back(std::move(it));
    }
    if (format == "cipg-run-1") {
      r.final_policy.kind = kGibbsPolicyKind;
      r.final_policy.arrays.emplace_back("u", result_json::matrix_from(j.at("final_policy")));
    } else {
      r.final_policy = result_json::policy_from(j.at("final_policy"));
    }
  } catch (const json::exception& e) {
    throw InputError(origin + " is malformed (" + e.what() + "); delete it to recompute that run");
  } catch (const std::runtime_error& e) {
    throw InputError(origin + " is malformed (" + e.what() + "); delete it to recompute that run");
  }
  return r;
}

}  // namespace cipg
