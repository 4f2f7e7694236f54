#include "sweeps/sweep.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <iomanip>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include <toml++/toml.h>

#include "algorithms/algorithm.h"
#include "core/toml_text.h"
#include "core/error.h"
#include "core/hash.h"
#include "core/io.h"
#include "core/rng.h"
#include "envs/registry.h"
#include "tasks/task.h"
#include "experiments/metrics.h"
#include "experiments/plot.h"
#include "experiments/results_io.h"
#include "experiments/stats.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxCells = 100000;
constexpr int kMaxSamples = 100000;
constexpr size_t kMaxGroups = 8;  // series per sweep figure before falling back to one scatter
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// True if `dir` is absent or holds nothing but a lock file.
bool folder_is_empty(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  if (!fs::is_directory(dir, ec)) return false;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename() != ".lock") return false;
  return true;
}

bool is_special_axis(const std::string& name) { return name == "env" || name == "backend" || name == "algorithm"; }

const std::string kEnvPrefix = "env_params.";

// The kind of a TOML value with its article, for messages ("an integer").
std::string node_type(const toml::node& n) {
  if (n.is_string()) return "a string";
  if (n.is_integer()) return "an integer";
  if (n.is_floating_point()) return "a floating-point";
  if (n.is_boolean()) return "a boolean";
  if (n.is_array()) return "an array";
  if (n.is_table()) return "a table";
  return "a date/time";
}

// What an axis name refers to, for type checks.
struct AxisTarget {
  ParamSpec::Kind kind = ParamSpec::Kind::kReal;
  std::string valid;     // "a finite number in [0, 1]"
  bool checked = true;   // false: an env parameter of an environment that could not be looked up
  bool experiment_param = false;
};

// A value of an axis given in the file.
struct RawAxis {
  std::string name, key;
  SweepAxis::Kind kind = SweepAxis::Kind::kGrid;
  const toml::node* node = nullptr;
  toml::source_position pos{};
};

void collect_axes(const toml::table& t, const std::string& prefix, SweepAxis::Kind kind, std::vector<RawAxis>& out) {
  for (const auto& [k, node] : t) {
    const std::string name(k.str());
    if (name == "env_params" && node.is_table()) {
      for (const auto& [ek, enode] : *node.as_table())
        out.push_back({kEnvPrefix + std::string(ek.str()), prefix + ".env_params." + std::string(ek.str()), kind,
                       &enode, enode.source().begin});
      continue;
    }
    // a quoted dotted key ("env_params.x") is shown quoted, to tell it from the table form
    const std::string shown = name.find('.') == std::string::npos ? name : "\"" + name + "\"";
    out.push_back({name, prefix + "." + shown, kind, &node, node.source().begin});
  }
}

// A TOML scalar as the text of a value of `target`'s kind; throws InputError naming `where`.
std::string scalar_text(const toml::node& node, const AxisTarget& target, const std::string& where,
                        const std::string& origin) {
  auto wrong = [&]() {
    return InputError(origin + ": " + where + " has " + node_type(node) + " value; expected " + target.valid);
  };
  if (!target.checked) {
    if (auto s = node.as_string()) return s->get();
    if (auto i = node.as_integer()) return std::to_string(i->get());
    if (auto f = node.as_floating_point()) return format_double(f->get());
    if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
    throw InputError(origin + ": " + where + " has " + node_type(node) + " value; expected a number, boolean or string");
  }
  switch (target.kind) {
    case ParamSpec::Kind::kChoice:
      if (auto s = node.as_string()) return s->get();
      throw wrong();
    case ParamSpec::Kind::kBoolean:
      if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
      throw wrong();
    case ParamSpec::Kind::kReal:
    case ParamSpec::Kind::kInteger:
      if (auto i = node.as_integer()) return std::to_string(i->get());
      if (auto f = node.as_floating_point()) {
        if (!std::isfinite(f->get())) throw InputError(origin + ": " + where + " is not finite");
        return format_double(f->get());
      }
      throw wrong();
  }
  throw wrong();
}

std::string canonical_env_value(const std::string& text, ParamSpec::Kind kind) {
  double v = 0;
  if ((kind == ParamSpec::Kind::kReal || kind == ParamSpec::Kind::kInteger) && parse_double(text, v))
    return format_double(v);
  return text;
}

std::string describe_assignment(const std::vector<SweepAxis>& axes, const std::vector<std::string>& values) {
  std::vector<std::string> parts;
  for (size_t a = 0; a < axes.size(); ++a) parts.push_back(axes[a].name + "=" + values[a]);
  return join_names(parts, ", ");
}

// The value of axis `name` in a resolved experiment, as text.
std::string resolved_value(const ExperimentSpec& spec, const std::string& name) {
  if (name == "env") return spec.env;
  if (name == "backend") return spec.backend;
  if (name == "algorithm") return spec.algorithm;
  if (name.rfind(kEnvPrefix, 0) == 0) {
    const std::string key = name.substr(kEnvPrefix.size());
    for (const auto& [k, v] : find_environment(spec.env, spec.backend).resolve(spec.env_params))
      if (k == key) return v;
    throw std::logic_error("sweep: environment parameter '" + key + "' vanished after resolution");
  }
  ExperimentSpec copy = spec;
  ParamList list;
  copy.bind(list);
  return list.get(name);
}

std::optional<std::string> plan_difference(const SweepPlan& a, const SweepPlan& b) {
  if (a.cells.size() != b.cells.size())
    return std::to_string(a.cells.size()) + " cells instead of " + std::to_string(b.cells.size());
  for (size_t c = 0; c < a.cells.size(); ++c)
    if (a.cells[c].folder != b.cells[c].folder ||
        experiment_config_toml(a.cells[c].spec) != experiment_config_toml(b.cells[c].spec))
      return b.cells[c].folder + " differs";
  return std::nullopt;
}

std::optional<std::string> read_optional(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) return std::nullopt;
  return read_file(p, "file");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
bool SweepAxis::numeric() const {
  return value_kind == ParamSpec::Kind::kReal || value_kind == ParamSpec::Kind::kInteger;
}

size_t SweepPlan::total_runs() const {
  size_t n = 0;
  for (const auto& c : cells) n += static_cast<size_t>(c.spec.runs);
  return n;
}

unsigned long long sweep_cell_seed(unsigned long long sweep_seed, const std::string& identity) {
  return derive_seed(sweep_seed, fnv1a("sweep-cell:" + identity));
}

bool SweepShard::owns(const SweepPlan& plan, size_t cell, int run) const {
  if (!enabled) return true;
  const size_t unit = plan.first_unit.at(cell) + static_cast<size_t>(run);
  return unit % static_cast<size_t>(count) == static_cast<size_t>(index);
}

std::string SweepShard::text() const { return std::to_string(index) + "/" + std::to_string(count); }

SweepShard parse_shard(const std::string& text, const std::string& option) {
  const size_t slash = text.find('/');
  SweepShard s;
  double i = -1, n = -1;
  if (slash == std::string::npos || !parse_double(text.substr(0, slash), i) || !parse_double(text.substr(slash + 1), n) ||
      i != std::floor(i) || n != std::floor(n) || n < 1 || n > 1e6 || i < 0 || i >= n)
    throw InputError(option + " '" + text + "' is invalid; expected i/N with integers 0 <= i < N (e.g. 0/4)");
  s.index = static_cast<int>(i);
  s.count = static_cast<int>(n);
  s.enabled = true;
  return s;
}

// ---------------------------------------------------------------------------------------------
SweepPlan parse_sweep(const std::string& text, const std::string& origin) {
  SweepPlan plan;
  plan.origin = origin;
  plan.text = text;
  const toml::table table = parse_toml_text(text, origin);
  const toml::node* sweep_node = table.get("sweep");
  if (!sweep_node)
    throw InputError(origin +
                     ": no [sweep] section; a sweep file is a `cipg run` configuration plus [sweep.grid] and/or "
                     "[sweep.random] (see docs/sweeps.md); for one experiment use `cipg run --config`");
  const toml::table* sweep = sweep_node->as_table();
  if (!sweep) throw InputError(origin + ": 'sweep' must be a table ([sweep.grid], [sweep.random])");
  toml::table base = table;
  base.erase("sweep");

  // ---- the axes as written
  std::vector<RawAxis> grid_raw, random_raw;
  std::optional<unsigned long long> random_seed;  // default: the base seed
  for (const auto& [k, node] : *sweep) {
    const std::string key(k.str());
    if (key == "grid") {
      const toml::table* g = node.as_table();
      if (!g) throw InputError(origin + ": 'sweep.grid' must be a table ([sweep.grid] with name = [values])");
      collect_axes(*g, "sweep.grid", SweepAxis::Kind::kGrid, grid_raw);
    } else if (key == "random") {
      const toml::table* r = node.as_table();
      if (!r) throw InputError(origin + ": 'sweep.random' must be a table ([sweep.random] with samples and seed)");
      bool has_samples = false;
      for (const auto& [rk, rnode] : *r) {
        const std::string rkey(rk.str());
        if (rkey == "samples") {
          const auto v = rnode.as_integer();
          if (!v || v->get() < 1 || v->get() > kMaxSamples)
            throw InputError(origin + ": sweep.random.samples must be an integer in [1, " +
                             std::to_string(kMaxSamples) + "]");
          plan.random_samples = static_cast<int>(v->get());
          has_samples = true;
        } else if (rkey == "seed") {
          const auto v = rnode.as_integer();
          if (!v || v->get() < 0) throw InputError(origin + ": sweep.random.seed must be a non-negative integer");
          random_seed = static_cast<unsigned long long>(v->get());
        } else if (rkey == "uniform" || rkey == "log_uniform") {
          const toml::table* t = rnode.as_table();
          if (!t)
            throw InputError(origin + ": 'sweep.random." + rkey + "' must be a table ([sweep.random." + rkey +
                             "] with name = [low, high])");
          collect_axes(*t, "sweep.random." + rkey,
                       rkey == "uniform" ? SweepAxis::Kind::kUniform : SweepAxis::Kind::kLogUniform, random_raw);
        } else {
          throw InputError(origin + ": unknown key 'sweep.random." + rkey +
                           "'; valid keys in [sweep.random]: samples, seed, uniform, log_uniform");
        }
      }
      if (!has_samples)
        throw InputError(origin + ": sweep.random.samples is required (the number of random draws, e.g. samples = 8)");
      if (random_raw.empty())
        throw InputError(origin +
                         ": [sweep.random] has no ranges; add [sweep.random.uniform] or [sweep.random.log_uniform] "
                         "with name = [low, high]");
    } else {
      throw InputError(origin + ": unknown key 'sweep." + key + "'; valid keys in [sweep]: grid, random");
    }
  }
  if (grid_raw.empty() && random_raw.empty())
    throw InputError(origin + ": [sweep] names no axes; add [sweep.grid] (name = [values]) or [sweep.random]");
  auto by_position = [](const RawAxis& a, const RawAxis& b) {
    return a.pos.line != b.pos.line ? a.pos.line < b.pos.line : a.pos.column < b.pos.column;
  };
  std::stable_sort(grid_raw.begin(), grid_raw.end(), by_position);
  std::stable_sort(random_raw.begin(), random_raw.end(), by_position);
  std::vector<RawAxis> raw = grid_raw;
  raw.insert(raw.end(), random_raw.begin(), random_raw.end());
  {
    std::map<std::string, std::string> seen;
    for (const auto& a : raw) {
      auto [it, fresh] = seen.emplace(a.name, a.key);
      if (!fresh)
        throw InputError(origin + ": axis '" + a.name + "' is given twice (" + it->second + " and " + a.key +
                         "); give each axis once");
    }
  }

  // ---- what each axis refers to
  auto base_text = [&](const char* key) -> std::string {
    if (const toml::node* n = base.get(key))
      if (auto s = n->as_string()) return s->get();
    for (const auto& a : grid_raw)
      if (a.name == key)
        if (const toml::array* arr = a.node->as_array(); arr && !arr->empty())
          if (auto s = arr->get(0)->as_string()) return s->get();
    return "";
  };
  const std::string context_env = base_text("env");
  const std::string context_backend = base_text("backend").empty() ? "analytic" : base_text("backend");
  std::optional<std::vector<ParamSpec>> env_specs;
  try {
    env_specs = find_environment(context_env, context_backend).params();
  } catch (const InputError&) {
    // an unknown environment is reported when the cells are resolved
  }
  ExperimentSpec probe;
  if (env_specs) probe.features = find_task(context_env).features;  // the feature parameters of the base task
  ParamList probe_list;
  probe.bind(probe_list);
  const std::vector<ParamSpec> param_specs = probe_list.specs();
  auto valid_axes = [&] {
    std::string env_list;
    if (env_specs) {
      std::vector<std::string> names;
      for (const auto& s : *env_specs) names.push_back(kEnvPrefix + s.name);
      env_list = join_names(names, ", ");
    } else {
      env_list = "env_params.<name>";
    }
    return "env, backend, algorithm, " + env_list + ", " + probe_list.names();
  };
  auto target_of = [&](const RawAxis& a) {
    AxisTarget t;
    if (is_special_axis(a.name)) {
      t.kind = ParamSpec::Kind::kChoice;
      if (a.name == "env") t.valid = "an environment name (one of: " + join_names(environment_ids(), ", ") + ")";
      if (a.name == "backend") t.valid = "a backend name (analytic, bullet, box2d)";
      if (a.name == "algorithm") t.valid = "an algorithm name (one of: " + join_names(algorithm_names()) + ")";
      return t;
    }
    if (a.name.rfind(kEnvPrefix, 0) == 0) {
      const std::string key = a.name.substr(kEnvPrefix.size());
      if (!env_specs) {
        t.checked = false;
        return t;
      }
      for (const auto& s : *env_specs)
        if (s.name == key) {
          t.kind = s.kind;
          t.valid = s.valid_values();
          return t;
        }
      throw InputError(origin + ": unknown axis '" + a.key + "'; valid axes: " + valid_axes());
    }
    for (const auto& s : param_specs)
      if (s.name == a.name) {
        t.kind = s.kind;
        t.valid = s.valid_values();
        t.experiment_param = true;
        return t;
      }
    throw InputError(origin + ": unknown axis '" + a.key + "'; valid axes: " + valid_axes());
  };

  // ---- values and ranges
  for (const RawAxis& a : raw) {
    const AxisTarget target = target_of(a);
    SweepAxis axis;
    axis.name = a.name;
    axis.key = a.key;
    axis.kind = a.kind;
    axis.value_kind = target.kind;
    const toml::array* arr = a.node->as_array();
    if (a.kind == SweepAxis::Kind::kGrid) {
      if (!arr)
        throw InputError(origin + ": " + a.key + " has " + node_type(*a.node) + " value; expected an array of " +
                         (target.valid.empty() ? std::string("values") : "values, each " + target.valid) +
                         " (e.g. " + a.name + " = [a, b])");
      if (arr->empty()) throw InputError(origin + ": " + a.key + " is empty; give at least one value");
      std::set<std::string> seen;
      for (size_t i = 0; i < arr->size(); ++i) {
        const std::string where = a.key + "[" + std::to_string(i) + "]";
        std::string value = scalar_text(*arr->get(i), target, where, origin);
        if (target.experiment_param) {
          probe_list.set(a.name, value, origin + ": " + where);
          value = probe_list.get(a.name);
        } else if (a.name == "algorithm") {
          try {
            find_algorithm(value);
          } catch (const InputError& e) {
            throw InputError(origin + ": " + where + ": " + e.what());
          }
        } else if (!is_special_axis(a.name)) {
          value = canonical_env_value(value, target.kind);
        }
        if (!seen.insert(value).second)
          throw InputError(origin + ": " + a.key + " lists the value " + value + " twice; give each value once");
        axis.values.push_back(value);
      }
    } else {
      const char* range_kind = a.kind == SweepAxis::Kind::kUniform ? "uniform" : "log_uniform";
      if (is_special_axis(a.name) || target.kind == ParamSpec::Kind::kChoice ||
          target.kind == ParamSpec::Kind::kBoolean || !target.checked)
        throw InputError(origin + ": " + a.key + ": '" + a.name +
                         "' is not a numeric parameter and cannot be sampled; list its values in [sweep.grid]");
      auto number = [](const toml::node* n, double& out) {
        if (!n) return false;
        if (auto i = n->as_integer()) {
          out = static_cast<double>(i->get());
          return true;
        }
        if (auto f = n->as_floating_point()) {
          out = f->get();
          return std::isfinite(out);
        }
        return false;
      };
      if (!arr || arr->size() != 2 || !number(arr->get(0), axis.low) || !number(arr->get(1), axis.high))
        throw InputError(origin + ": " + a.key + " must be a range [low, high] of two finite numbers (" + range_kind +
                         " draws between them); got " + node_type(*a.node) +
                         (arr ? " of " + std::to_string(arr->size()) + " elements" : ""));
      if (axis.low > axis.high)
        throw InputError(origin + ": " + a.key + " = [" + format_double(axis.low) + ", " + format_double(axis.high) +
                         "] has low > high; give [low, high] with low <= high");
      if (a.kind == SweepAxis::Kind::kLogUniform && axis.low <= 0)
        throw InputError(origin + ": " + a.key + " = [" + format_double(axis.low) + ", " + format_double(axis.high) +
                         "]: log_uniform needs 0 < low <= high");
      if (target.kind == ParamSpec::Kind::kInteger &&
          (axis.low != std::floor(axis.low) || axis.high != std::floor(axis.high)))
        throw InputError(origin + ": " + a.key + ": '" + a.name + "' is an integer parameter; give integer bounds");
      if (target.experiment_param) {
        probe_list.set(a.name, format_double(axis.low), origin + ": " + a.key + " (low)");
        probe_list.set(a.name, format_double(axis.high), origin + ": " + a.key + " (high)");
      }
    }
    plan.axes.push_back(std::move(axis));
  }

  // ---- the cells
  size_t grid_cells = 1;
  for (const auto& axis : plan.axes)
    if (axis.kind == SweepAxis::Kind::kGrid) {
      grid_cells *= axis.values.size();
      if (grid_cells > kMaxCells) break;
    }
  const size_t samples = plan.random_samples > 0 ? static_cast<size_t>(plan.random_samples) : 1;
  if (grid_cells > kMaxCells || grid_cells * samples > kMaxCells)
    throw InputError(origin + ": the sweep has more than " + std::to_string(kMaxCells) +
                     " cells; split it into several sweep files");
  const size_t n_cells = grid_cells * samples;
  const int width = std::max(3, static_cast<int>(std::to_string(n_cells - 1).size()));
  bool seed_axis = false;
  for (const auto& axis : plan.axes) seed_axis = seed_axis || axis.name == "seed";

  std::set<std::string> identities;
  plan.cells.reserve(n_cells);
  for (size_t c = 0; c < n_cells; ++c) {
    SweepCell cell;
    cell.index = static_cast<int>(c);
    std::ostringstream folder;
    folder << "cell_" << std::setw(width) << std::setfill('0') << c;
    cell.folder = folder.str();
    std::vector<std::string> values(plan.axes.size());
    size_t g = c / samples;
    const uint64_t sample = c % samples;
    for (size_t a = plan.axes.size(); a-- > 0;) {
      const SweepAxis& axis = plan.axes[a];
      if (axis.kind != SweepAxis::Kind::kGrid) continue;
      values[a] = axis.values[g % axis.values.size()];
      g /= axis.values.size();
    }
    // the random seed defaults to the base seed, known once the first cell is resolved
    auto draw = [&](const SweepAxis& axis, unsigned long long parent) {
      Rng rng(derive_seed(parent, fnv1a(axis.name), sample));
      const double u = rng.uniform();
      double v = 0;
      if (axis.kind == SweepAxis::Kind::kUniform) {
        v = axis.value_kind == ParamSpec::Kind::kInteger ? axis.low + std::floor(u * (axis.high - axis.low + 1))
                                                         : axis.low + (axis.high - axis.low) * u;
      } else {
        v = std::exp(std::log(axis.low) + (std::log(axis.high) - std::log(axis.low)) * u);
        if (axis.value_kind == ParamSpec::Kind::kInteger) v = std::round(v);
      }
      return format_double(std::clamp(v, axis.low, axis.high));
    };
    // `with_seed_axis` false leaves a `seed` axis out (to read the base seed)
    auto resolve = [&](const std::vector<std::string>& vals, bool with_seed_axis) {
      toml::table cell_table = base;
      ParamMap env_overrides, overrides;
      for (size_t a = 0; a < plan.axes.size(); ++a) {
        const std::string& name = plan.axes[a].name;
        if (name == "seed" && !with_seed_axis) continue;
        if (is_special_axis(name))
          cell_table.insert_or_assign(name, vals[a]);
        else if (name.rfind(kEnvPrefix, 0) == 0)
          env_overrides[name.substr(kEnvPrefix.size())] = vals[a];
        else
          overrides[name] = vals[a];
      }
      std::ostringstream cell_text;
      cell_text << cell_table << '\n';
      try {
        return parse_experiment_config(cell_text.str(), origin, env_overrides, overrides);
      } catch (const InputError& e) {
        const std::string msg = e.what();
        const std::string where = "sweep " + cell.folder + " (" + describe_assignment(plan.axes, vals) + ")";
        throw InputError(msg.rfind(origin, 0) == 0 ? msg + " [in " + where + "]" : origin + ": " + where + ": " + msg);
      }
    };
    if (c == 0) {
      // the base seed (file or default) parents the cells' seeds and, by default, the random draws
      std::vector<std::string> probe_values = values;
      for (size_t a = 0; a < plan.axes.size(); ++a)
        if (plan.axes[a].kind != SweepAxis::Kind::kGrid) probe_values[a] = format_double(plan.axes[a].low);
      plan.seed = resolve(probe_values, false).seed;
      plan.random_seed = random_seed.value_or(plan.seed);
    }
    for (size_t a = 0; a < plan.axes.size(); ++a)
      if (plan.axes[a].kind != SweepAxis::Kind::kGrid) values[a] = draw(plan.axes[a], plan.random_seed);
    cell.spec = resolve(values, true);
    std::vector<std::pair<std::string, std::string>> named;
    for (size_t a = 0; a < plan.axes.size(); ++a) {
      cell.values.push_back(resolved_value(cell.spec, plan.axes[a].name));
      named.emplace_back(plan.axes[a].name, cell.values.back());
    }
    std::sort(named.begin(), named.end());
    std::vector<std::string> parts;
    for (const auto& [n, v] : named) parts.push_back(n + "=" + v);
    cell.identity = join_names(parts, ";");
    if (!identities.insert(cell.identity).second)
      throw InputError(origin + ": " + cell.folder + " repeats an earlier cell (" + cell.identity +
                       "); an axis lists the same value twice");
    if (!seed_axis) cell.spec.seed = sweep_cell_seed(plan.seed, cell.identity);
    plan.cells.push_back(std::move(cell));
  }
  size_t unit = 0;
  for (const auto& cell : plan.cells) {
    plan.first_unit.push_back(unit);
    unit += static_cast<size_t>(cell.spec.runs);
  }
  return plan;
}

SweepPlan load_sweep(const fs::path& file) { return parse_sweep(read_file(file, "sweep file"), file.string()); }

// ---------------------------------------------------------------------------------------------
std::vector<ExperimentJob> sweep_jobs(const SweepPlan& plan, const fs::path& out) {
  std::vector<ExperimentJob> jobs;
  jobs.reserve(plan.cells.size());
  for (const auto& cell : plan.cells) jobs.push_back({cell.spec, out / cell.folder});
  return jobs;
}

SweepFolderLock::SweepFolderLock(const fs::path& dir) {
  const fs::path path = dir / ".lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError("output folder '" + dir.string() + "': cannot create its lock file " + path.string());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    throw InputError("output folder '" + dir.string() + "' is in use by another cipg process" +
                     (n > 0 ? " (pid " + std::string(pid, static_cast<size_t>(n)) + ")" : std::string()) +
                     "; wait for it to end (or stop it) before resuming");
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // the pid is only informative
  }
}

SweepFolderLock::SweepFolderLock(SweepFolderLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

SweepFolderLock& SweepFolderLock::operator=(SweepFolderLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

SweepFolderLock::~SweepFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

SweepFolderLock prepare_sweep_folder(const SweepPlan& plan, const fs::path& out, bool resume,
                                     const SweepShard& shard) {
  const bool empty = folder_is_empty(out);
  if (!resume && !empty)
    throw InputError("output folder '" + out.string() +
                     "' already holds results; pass --resume to finish them, or choose another --out");
  ensure_writable_directory(out, "output folder");
  SweepFolderLock lock(out);
  const fs::path sweep_file = out / "sweep.toml";
  const std::string shard_text = shard.enabled ? shard.text() + "\n" : "";
  std::error_code ec;
  if (resume && fs::exists(sweep_file, ec)) {
    const SweepPlan old = parse_sweep(read_file(sweep_file, "sweep file"), sweep_file.string());
    if (auto diff = plan_difference(old, plan))
      throw InputError("cannot resume into '" + out.string() + "': its sweep.toml defines different cells (" + *diff +
                       "); resume with the same sweep file, or choose another --out");
    const std::string held = read_optional(out / "SHARD").value_or("");
    if (held != shard_text) {
      auto what = [](const std::string& s) {
        return s.empty() ? std::string("an unsharded sweep") : "shard " + s.substr(0, s.size() - 1);
      };
      throw InputError("cannot resume into '" + out.string() + "': it holds " + what(held) + ", not " +
                       what(shard_text));
    }
  } else if (resume && !empty) {
    throw InputError("cannot resume into '" + out.string() + "': it is not a sweep folder (no sweep.toml)");
  } else {
    write_file_atomic(sweep_file, plan.text);
    if (shard.enabled) write_file_atomic(out / "SHARD", shard_text);
  }
  std::ostringstream cells;
  cells << "cell,folder,seed";
  for (const auto& axis : plan.axes) cells << ',' << axis.name;
  cells << ",runs\n";
  for (const auto& cell : plan.cells) {
    cells << cell.index << ',' << cell.folder << ',' << cell.spec.seed;
    for (const auto& v : cell.values) cells << ',' << v;
    cells << ',' << cell.spec.runs << '\n';
  }
  write_file_atomic(out / "cells.csv", cells.str());
  write_file_atomic(out / "STATUS", "running\n");
  return lock;
}

SweepOutcome finish_sweep(const SweepPlan& plan, const fs::path& out, const std::vector<ExperimentJob>& jobs,
                          JobsProgress& progress, const SweepOptions& options) {
  JobsOutcome jobs_outcome = finish_jobs(jobs, progress, options.figures);
  SweepOutcome outcome;
  outcome.cells = plan.cells.size();
  outcome.computed = jobs_outcome.computed;
  outcome.reused = jobs_outcome.reused;
  outcome.warnings = jobs_outcome.warnings;
  outcome.complete = jobs_outcome.complete;
  size_t missing = 0, held = 0;
  std::vector<std::string> unfinished;
  for (size_t c = 0; c < plan.cells.size(); ++c) {
    bool all = true, missing_here = false;
    for (size_t r = 0; r < progress.slots[c].size(); ++r) {
      if (progress.owned[c][r]) ++outcome.runs;
      if (progress.slots[c][r]) {
        ++held;
      } else {
        all = false;
        if (progress.owned[c][r]) {
          ++missing;
          missing_here = true;
        }
      }
    }
    if (all) ++outcome.cells_complete;
    if (missing_here) unfinished.push_back(plan.cells[c].folder);
  }
  if (outcome.cells_complete == outcome.cells) {
    write_sweep_summary(plan, out, jobs_outcome.runs);
    if (options.figures)
      for (auto& w : write_sweep_figures(plan, out, jobs_outcome.runs)) outcome.warnings.push_back(w);
    write_file_atomic(out / "STATUS", "complete: " + std::to_string(plan.cells.size()) + " cells, " +
                                          std::to_string(plan.total_runs()) + " runs\n");
  } else if (outcome.complete) {
    write_file_atomic(out / "STATUS", "shard " + options.shard.text() + " complete: holds " + std::to_string(held) +
                                          " of " + std::to_string(plan.total_runs()) +
                                          " runs\ncombine all shard folders with `cipg sweep merge OUT DIR...`\n");
  } else {
    std::vector<std::string> shown(unfinished.begin(), unfinished.begin() + std::min<size_t>(unfinished.size(), 10));
    write_file_atomic(out / "STATUS", "incomplete: " + std::to_string(missing) + " of " +
                                          std::to_string(outcome.runs) + " runs missing in " +
                                          std::to_string(unfinished.size()) + " cells (" + join_names(shown, ", ") +
                                          (unfinished.size() > shown.size() ? ", ..." : "") +
                                          ")\nrun the same command with --resume to compute only these\n");
  }
  std::sort(outcome.warnings.begin(), outcome.warnings.end());
  outcome.warnings.erase(std::unique(outcome.warnings.begin(), outcome.warnings.end()), outcome.warnings.end());
  return outcome;
}

SweepOutcome run_sweep(const SweepPlan& plan, const fs::path& out, const SweepOptions& options) {
  const SweepFolderLock lock = prepare_sweep_folder(plan, out, options.resume, options.shard);
  const std::vector<ExperimentJob> jobs = sweep_jobs(plan, out);
  RunOwnership owned;
  if (options.shard.enabled)
    owned = [&](size_t cell, int run) { return options.shard.owns(plan, cell, run); };
  JobsProgress progress = prepare_jobs(jobs, options.resume, owned);
  RunnerOptions runner = options.runner;
  if (runner.label.empty()) runner.label = "sweep";
  run_tasks(progress.tasks, runner, [&](size_t i, RunResult&& r) {
    store_finished_run(jobs, progress.task_job[i], std::move(r), progress);
  });
  return finish_sweep(plan, out, jobs, progress, options);
}

SweepOutcome merge_sweep_parts(const fs::path& out, const std::vector<fs::path>& parts, bool figures) {
  require_input(!parts.empty(), "sweep merge: give the output folder and at least one sweep folder to merge");
  std::error_code ec;
  for (const auto& p : parts) {
    if (!fs::exists(p / "sweep.toml", ec))
      throw InputError("sweep merge: '" + p.string() + "' is not a sweep folder (it has no sweep.toml)");
    if (fs::exists(out, ec) && fs::equivalent(out, p, ec))
      throw InputError("sweep merge: the output folder '" + out.string() + "' is also an input; choose a new folder");
  }
  const SweepPlan plan = load_sweep(parts[0] / "sweep.toml");
  std::vector<std::optional<SweepShard>> shards;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) {
      const SweepPlan other = load_sweep(parts[i] / "sweep.toml");
      if (auto diff = plan_difference(plan, other))
        throw InputError("sweep merge: '" + parts[i].string() + "' holds a different sweep than '" +
                         parts[0].string() + "' (" + *diff + ")");
    }
    std::optional<SweepShard> shard;
    if (auto text = read_optional(parts[i] / "SHARD")) {
      std::string t = *text;
      while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
      shard = parse_shard(t, (parts[i] / "SHARD").string());
    }
    shards.push_back(shard);
  }
  std::vector<std::vector<std::optional<RunResult>>> found(plan.cells.size());
  std::vector<std::string> missing;
  std::set<std::string> missing_shards;
  for (size_t c = 0; c < plan.cells.size(); ++c) {
    const SweepCell& cell = plan.cells[c];
    found[c].resize(static_cast<size_t>(cell.spec.runs));
    for (int r = 0; r < cell.spec.runs; ++r) {
      for (const auto& p : parts)
        if (auto rec = read_run_record(p / cell.folder, cell.spec, r)) {
          found[c][static_cast<size_t>(r)] = std::move(*rec);
          break;
        }
      if (found[c][static_cast<size_t>(r)]) continue;
      missing.push_back(cell.folder + " run " + std::to_string(r));
      for (size_t i = 0; i < shards.size(); ++i)
        if (shards[i] && shards[i]->owns(plan, c, r))
          missing_shards.insert(shards[i]->text() + " ('" + parts[i].string() + "')");
      if (!shards.empty() && shards[0]) {
        SweepShard owner = *shards[0];
        owner.index = static_cast<int>((plan.first_unit[c] + static_cast<size_t>(r)) % static_cast<size_t>(owner.count));
        bool given = false;
        for (const auto& s : shards) given = given || (s && s->count == owner.count && s->index == owner.index);
        if (!given) missing_shards.insert(owner.text() + " (not given)");
      }
    }
  }
  if (!missing.empty()) {
    std::vector<std::string> shown(missing.begin(), missing.begin() + std::min<size_t>(missing.size(), 8));
    throw InputError("sweep merge: " + std::to_string(missing.size()) + " of " + std::to_string(plan.total_runs()) +
                     " runs are in none of the given folders (" + join_names(shown, ", ") +
                     (missing.size() > shown.size() ? ", ..." : "") + ")" +
                     (missing_shards.empty()
                          ? std::string()
                          : "; they belong to shard " +
                                join_names(std::vector<std::string>(missing_shards.begin(), missing_shards.end()), ", ")) +
                     "; finish them with `cipg sweep SPEC --shard i/N --resume -o DIR`, then merge again");
  }
  const SweepShard unsharded;
  const SweepFolderLock lock = prepare_sweep_folder(plan, out, false, unsharded);
  const std::vector<ExperimentJob> jobs = sweep_jobs(plan, out);
  JobsProgress progress = prepare_jobs(jobs, false);
  for (size_t i = 0; i < progress.tasks.size(); ++i) {
    const size_t c = progress.task_job[i];
    const int r = progress.tasks[i].run;
    store_finished_run(jobs, c, std::move(*found[c][static_cast<size_t>(r)]), progress);
  }
  SweepOptions options;
  options.figures = figures;
  SweepOutcome outcome = finish_sweep(plan, out, jobs, progress, options);
  outcome.reused = outcome.computed;
  outcome.computed = 0;
  return outcome;
}

// ---------------------------------------------------------------------------------------------
namespace {

std::vector<MetricInfo> sweep_metrics(const std::string& env) { return task_metrics(find_task(env), true); }

// One cell's statistics of one metric over its non-diverged runs.
struct CellMetric {
  int used = 0, excluded = 0;
  MeanInterval final_value, average;
};

CellMetric cell_metric(const ExperimentSpec& spec, const std::vector<RunResult>& runs, double IterationMetrics::*field) {
  CellMetric m;
  std::vector<double> finals, averages;
  const size_t last = static_cast<size_t>(spec.iterations);
  for (const auto& r : runs) {
    if (r.diverged) {
      ++m.excluded;
      continue;
    }
    ++m.used;
    finals.push_back(r.iterations.size() > last ? r.iterations[last].*field : kNaN);
    double sum = 0;
    int n = 0;
    for (const auto& it : r.iterations)
      if (std::isfinite(it.*field)) {
        sum += it.*field;
        ++n;
      }
    averages.push_back(n > 0 ? sum / n : kNaN);
  }
  m.final_value = mean_interval(finals);
  m.average = mean_interval(averages);
  return m;
}

std::string csv(double x) { return std::isfinite(x) ? format_double(x) : ""; }

std::string file_safe(const std::string& s) {
  std::string out;
  for (char ch : s) out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_') ? ch : '_';
  return out;
}

}  // namespace

void write_sweep_summary(const SweepPlan& plan, const fs::path& out, const std::vector<std::vector<RunResult>>& runs) {
  std::ostringstream s;
  s << "cell,folder";
  for (const auto& axis : plan.axes) s << ',' << axis.name;
  s << ",seed,metric,runs_used,runs_excluded,final_iteration,final_mean,final_lo,final_hi,average_mean,average_lo,"
       "average_hi,train_cpu_s,eval_cpu_s\n";
  for (size_t c = 0; c < plan.cells.size(); ++c) {
    const SweepCell& cell = plan.cells[c];
    double train = 0, eval = 0;
    for (const auto& r : runs[c]) {
      train += r.train_cpu_seconds;
      eval += r.eval_cpu_seconds;
    }
    for (const MetricInfo& metric : sweep_metrics(cell.spec.env)) {
      const CellMetric m = cell_metric(cell.spec, runs[c], metric.field);
      s << cell.index << ',' << cell.folder;
      for (const auto& v : cell.values) s << ',' << v;
      s << ',' << cell.spec.seed << ',' << metric.name << ',' << m.used << ',' << m.excluded << ','
        << cell.spec.iterations << ',' << csv(m.final_value.mean) << ',' << csv(m.final_value.low) << ','
        << csv(m.final_value.high) << ',' << csv(m.average.mean) << ',' << csv(m.average.low) << ','
        << csv(m.average.high) << ',' << format_double(train) << ',' << format_double(eval) << '\n';
    }
  }
  write_file_atomic(out / "summary.csv", s.str());
}

std::vector<std::string> write_sweep_figures(const SweepPlan& plan, const fs::path& out,
                                             const std::vector<std::vector<RunResult>>& runs) {
  std::vector<std::string> warnings;
  std::vector<MetricInfo> metrics;  // union over the cells' tasks, in the catalogue's order
  for (const MetricInfo& m : metric_catalogue()) {
    bool used = false;
    for (const auto& cell : plan.cells)
      for (const MetricInfo& cm : sweep_metrics(cell.spec.env)) used = used || std::string(cm.name) == m.name;
    if (used) metrics.push_back(m);
  }
  bool same_iterations = true;
  for (const auto& cell : plan.cells) same_iterations = same_iterations && cell.spec.iterations == plan.cells[0].spec.iterations;
  for (const MetricInfo& metric : metrics) {
    std::vector<std::optional<CellMetric>> stats(plan.cells.size());
    for (size_t c = 0; c < plan.cells.size(); ++c) {
      bool applies = false;
      for (const MetricInfo& cm : sweep_metrics(plan.cells[c].spec.env)) applies = applies || std::string(cm.name) == metric.name;
      if (applies) stats[c] = cell_metric(plan.cells[c].spec, runs[c], metric.field);
    }
    for (size_t a = 0; a < plan.axes.size(); ++a) {
      const SweepAxis& axis = plan.axes[a];
      bool other_random = false;
      for (size_t b = 0; b < plan.axes.size(); ++b)
        other_random = other_random || (b != a && plan.axes[b].kind != SweepAxis::Kind::kGrid);
      std::vector<std::string> group_names;
      std::vector<std::vector<size_t>> groups;
      for (size_t c = 0; c < plan.cells.size(); ++c) {
        if (!stats[c]) continue;
        std::vector<std::string> parts;
        for (size_t b = 0; b < plan.axes.size(); ++b)
          if (b != a) parts.push_back(plan.axes[b].name + "=" + plan.cells[c].values[b]);
        const std::string key = join_names(parts, ", ");
        auto it = std::find(group_names.begin(), group_names.end(), key);
        if (it == group_names.end()) {
          group_names.push_back(key);
          groups.emplace_back();
          it = group_names.end() - 1;
        }
        groups[static_cast<size_t>(it - group_names.begin())].push_back(c);
      }
      const bool scatter = other_random || groups.size() > kMaxGroups;
      if (scatter) {
        std::vector<size_t> all;
        for (const auto& g : groups) all.insert(all.end(), g.begin(), g.end());
        groups = {all};
        group_names = {"all cells"};
      }
      auto x_of = [&](size_t c) {
        const std::string& v = plan.cells[c].values[a];
        double x = 0;
        if (axis.numeric() && parse_double(v, x)) return x;
        if (axis.kind == SweepAxis::Kind::kGrid) {
          const auto it = std::find(axis.values.begin(), axis.values.end(), v);
          if (it != axis.values.end()) return static_cast<double>(it - axis.values.begin());
        }
        return kNaN;
      };
      Figure f;
      f.title = std::string(metric.label) + (same_iterations ? " after iteration " + std::to_string(plan.cells[0].spec.iterations)
                                                            : " at the final iteration") +
                " vs " + axis.name;
      f.xlabel = axis.name;
      f.ylabel = std::string(metric.label) + " (mean over runs, 95% interval)";
      if (std::string(metric.name) == "success_rate") f.y_range = std::make_pair(-0.02, 1.02);
      if (!axis.numeric() && axis.kind == SweepAxis::Kind::kGrid)
        for (size_t i = 0; i < axis.values.size(); ++i) f.x_tics.emplace_back(static_cast<double>(i), axis.values[i]);
      double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x;
      for (size_t g = 0; g < groups.size(); ++g) {
        Series s;
        s.title = group_names[g].empty() ? std::string(metric.name) : group_names[g];
        s.style = (axis.kind != SweepAxis::Kind::kGrid || scatter) ? Series::Style::kPoints : Series::Style::kErrorBars;
        std::vector<std::pair<double, size_t>> order;
        for (size_t c : groups[g]) order.emplace_back(x_of(c), c);
        std::stable_sort(order.begin(), order.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
        for (const auto& [x, c] : order) {
          const MeanInterval& mi = stats[c]->final_value;
          if (!std::isfinite(x) || !std::isfinite(mi.mean)) continue;
          s.x.push_back(x);
          s.y.push_back(mi.mean);
          s.lo.push_back(mi.low);
          s.hi.push_back(mi.high);
          lo_x = std::min(lo_x, x);
          hi_x = std::max(hi_x, x);
        }
        if (!s.x.empty()) f.series.push_back(std::move(s));
      }
      if (f.series.empty()) continue;
      f.log_x = axis.numeric() && lo_x > 0 &&
                (axis.kind == SweepAxis::Kind::kLogUniform || (axis.kind == SweepAxis::Kind::kGrid && hi_x >= 10 * lo_x));
      std::string error;
      if (!write_figure(f, out / "figures" / (std::string(metric.name) + "-vs-" + file_safe(axis.name)), &error))
        warnings.push_back(error);
    }
  }
  return warnings;
}

}  // namespace cipg
