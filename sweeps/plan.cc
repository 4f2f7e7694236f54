// Sweep files to plans: the axes as written, their values and ranges checked against what they
// vary, and every cell resolved to an experiment with its seed.
#include "sweeps/sweep.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <deque>
#include <iomanip>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include <toml++/toml.h>

#include "algorithms/algorithm.h"
#include "core/error.h"
#include "core/hash.h"
#include "core/interrupt.h"
#include "core/io.h"
#include "core/rng.h"
#include "core/toml_text.h"
#include "envs/registry.h"
#include "experiments/config_file.h"
#include "tasks/task.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxCells = 100000;
constexpr int kMaxSamples = 100000;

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
  bool unsigned64 = false;  // a seed: a string of digits fits too (the form for values >= 2^63)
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
  using Fit = TomlParamText::Fit;
  // unchecked: any scalar, even one that is not finite (the cell's resolution judges it)
  const TomlParamText value =
      toml_param_text(node, target.checked ? std::optional(target.kind) : std::nullopt, target.unsigned64);
  if (value.fit == Fit::kOk || (!target.checked && value.fit == Fit::kNotFinite)) return value.text;
  if (value.fit == Fit::kNotFinite) throw InputError(origin + ": " + where + " is not finite");
  throw InputError(origin + ": " + where + " has " + node_type(node) + " value; expected " +
                   (target.checked ? target.valid : std::string("a number, boolean or string")));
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
    for (const auto& [k, v] : spec.environment().resolve(spec.env_params))
      if (k == key) return v;
    throw std::logic_error("sweep: environment parameter '" + key + "' vanished after resolution");
  }
  ExperimentSpec copy = spec;
  ParamList list;
  copy.bind(list);
  return list.get(name);
}
}  // namespace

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
          // an integer, or a string of digits for the seeds TOML integers cannot hold (>= 2^63)
          const auto v = rnode.as_integer();
          const auto digits_node = rnode.as_string();
          const std::string digits_text = digits_node ? digits_node->get() : std::string();
          unsigned long long seed = 0;
          const bool digits =
              !digits_text.empty() && digits_text.find_first_not_of("0123456789") == std::string::npos;
          const char* first = digits_text.data();
          const char* last = first + digits_text.size();
          if (v && v->get() >= 0) {
            seed = static_cast<unsigned long long>(v->get());
          } else if (!digits || std::from_chars(first, last, seed).ec != std::errc()) {
            throw InputError(origin +
                             ": sweep.random.seed must be an integer in [0, 18446744073709551615] (from 2^63 on, "
                             "as a string: seed = \"18446744073709551615\")");
          }
          random_seed = seed;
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
  // the experiment parameters of the base experiment and of every algorithm the grid names: each
  // algorithm brings its own (a key that only some of them have is checked again per cell)
  std::vector<std::string> context_algorithms = {base_text("algorithm")};
  for (const auto& a : grid_raw)
    if (a.name == "algorithm")
      if (const toml::array* arr = a.node->as_array())
        for (const auto& v : *arr)
          if (auto s = v.as_string()) context_algorithms.push_back(s->get());
  std::optional<std::vector<ParamSpec>> env_specs;
  std::deque<ExperimentSpec> probes;  // (stable: the lists bind their fields)
  try {
    const EnvironmentEntry& env_entry = find_environment(context_env, context_backend);
    env_specs = env_entry.params();
    for (const std::string& name : context_algorithms) {
      try {
        probes.push_back(default_experiment(resolve_experiment(context_env, context_backend, name)));
      } catch (const InputError&) {
        // an unknown algorithm is reported with its axis value, or when the cells are resolved
      }
    }
  } catch (const InputError&) {
    // an unknown environment is reported when the cells are resolved
  }
  if (probes.empty()) probes.emplace_back();  // the run parameters (runs, seed, ...) without a task
  std::deque<ParamList> probe_lists(probes.size());
  for (size_t i = 0; i < probes.size(); ++i) probes[i].bind(probe_lists[i]);
  std::vector<ParamSpec> param_specs;  // every name once, from the first probe that has it
  std::vector<std::string> param_names;
  for (const ParamList& l : probe_lists)
    for (const ParamSpec& s : l.specs())
      if (std::find(param_names.begin(), param_names.end(), s.name) == param_names.end()) {
        param_specs.push_back(s);
        param_names.push_back(s.name);
      }
  // checks a value of experiment parameter `name` and returns it as canonical text
  auto canonical_param = [&](const std::string& name, const std::string& value, const std::string& context) {
    for (ParamList& l : probe_lists)
      if (l.has(name)) {
        l.set(name, value, context);
        return l.get(name);
      }
    throw std::logic_error("sweep: parameter '" + name + "' vanished");
  };
  auto valid_axes = [&] {
    std::string env_list;
    if (env_specs) {
      std::vector<std::string> names;
      for (const auto& s : *env_specs) names.push_back(kEnvPrefix + s.name);
      env_list = join_names(names, ", ");
    } else {
      env_list = "env_params.<name>";
    }
    return "env, backend, algorithm, " + env_list + ", " + join_names(param_names);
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
        t.unsigned64 = s.unsigned64;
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
          value = canonical_param(a.name, value, origin + ": " + where);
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
        canonical_param(a.name, format_double(axis.low), origin + ": " + a.key + " (low)");
        canonical_param(a.name, format_double(axis.high), origin + ": " + a.key + " (high)");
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
    // resolving a cell takes tens of microseconds: a sweep of 1e5 cells is stoppable while planned
    if (interrupt_requested()) throw Interrupted();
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

SweepPlan load_sweep(const fs::path& file) { return parse_sweep(read_input_file(file, "sweep file"), file.string()); }

}  // namespace cipg
