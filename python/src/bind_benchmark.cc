// cipg.benchmark's C++ side (python/cipg/benchmark.py, docs/python.md "Benchmark your agent"): a
// Python agent becomes a registered algorithm of the run engine, so it is trained under the task's
// protocol (m samples per iteration through a Sampler, the run seeds), evaluated by cipg's
// evaluation (batched where the task's environment has a SIMD batch: the agent then acts on a
// block of lanes per call), and written to the same resumable result folder as `cipg run`.
//
// The agent's shape (checked when it is used, with a TypeError naming what is missing):
//   factory(info) -> agent            once per run; info: a dict of the sizes, protocol, seed, params
//   agent.train_iteration(sampler)    one iteration: at most sampler.remaining samples
//   agent.act(obs, u) -> actions      obs (k x d float64), u (k uniforms in [0, 1), one per lane from
//                                     the episode's action stream): k actions in [0, num_actions)
//   agent.greedy(obs) -> actions      optional: the greedy actions (needed with eval_greedy = true)
//   agent.policy() -> dict            optional, instead of act: a registered policy kind's data,
//                                     {"kind": "gibbs", "arrays": {"u": n x m}, "settings": {}},
//                                     evaluated (and saved, rendered) by cipg itself
// Python runs one call at a time: the run engine releases the GIL and every call takes it back.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include "algorithms/algorithm.h"
#include "algorithms/policy_kind.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/io.h"
#include "core/output_folder.h"
#include "experiments/config_file.h"
#include "experiments/headline.h"
#include "experiments/jobs.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"

namespace cipg::python {
namespace {

constexpr const char* kPythonPolicyKind = "python";

// The agent's own parameters: reals by name, from the `params` dict of cipg.benchmark; they are
// experiment parameters (config.toml, overrides) like any algorithm's.
struct AgentParams {
  std::vector<std::pair<std::string, double>> values;
  void bind(ParamList& p) {
    for (auto& [name, value] : values) p.real(name, value, "", "a parameter of the Python agent");
  }
};

// What a registered "py-<name>" algorithm builds its agents from (replaced by each benchmark call).
struct AgentFactory {
  py::object factory;
  AgentParams defaults;
};

std::mutex g_factories_lock;
std::map<std::string, std::shared_ptr<AgentFactory>> g_factories;

std::shared_ptr<AgentFactory> factory_of(const std::string& algorithm) {
  std::lock_guard<std::mutex> g(g_factories_lock);
  const auto it = g_factories.find(algorithm);
  if (it == g_factories.end()) throw InputError("no Python agent is registered as '" + algorithm + "'");
  return it->second;
}

// The protocol's samples of one iteration, handed to agent.train_iteration (valid during the call).
class Sampler {
 public:
  Sampler(Environment& env, Rng& rng, int budget)
      : env_(env), rng_(rng), remaining_(budget), state_(static_cast<size_t>(env.spec().state.dim())),
        obs_(static_cast<size_t>(env.spec().observation.dim())) {}

  int remaining() const { return remaining_; }
  int used() const { return used_; }
  void close() { open_ = false; }

  // a training state drawn i.i.d. (the paper's samples): sample_state with the run's RNG, set it
  py::array_t<double> draw() {
    check_open();
    env_.sample_state(rng_, state_);
    env_.set_state(state_);
    env_.observe(obs_);
    placed_ = true;
    return to_array(obs_);
  }
  // a start state of an episode (the environment's own stream)
  py::array_t<double> reset() {
    check_open();
    env_.reset(obs_);
    placed_ = true;
    return to_array(obs_);
  }
  // one transition from the current state: (reward, next observation, terminated, truncated)
  py::tuple step(const py::handle& action) {
    check_open();
    require_input(placed_, "sampler.step: draw() or reset() a state first");
    if (remaining_ <= 0)
      throw InputError("sampler.step: the protocol's " + std::to_string(used_) +
                       " samples of this iteration are spent (sampler.remaining is 0)");
    const int64_t a = integer_scalar(action, "sampler.step action");
    require_input(a >= 0 && a < env_.spec().num_actions(), "sampler.step: action " + std::to_string(a) +
                                                               " is invalid; expected 0 to " +
                                                               std::to_string(env_.spec().num_actions() - 1));
    const StepResult r = env_.step(static_cast<int>(a), obs_);
    --remaining_;
    ++used_;
    placed_ = !r.done();  // after the end of an episode a new state must be drawn or reset
    return py::make_tuple(r.reward, to_array(obs_), r.terminated, r.truncated);
  }
  Rng& rng() {
    check_open();
    return rng_;
  }

 private:
  void check_open() const {
    if (!open_) throw InputError("this sampler belongs to a finished train_iteration call; use the one passed in");
  }
  Environment& env_;
  Rng& rng_;
  int remaining_, used_ = 0;
  bool open_ = true, placed_ = false;
  std::vector<double> state_, obs_;
};

py::object attribute(const py::object& agent, const char* name) {
  return py::hasattr(agent, name) ? agent.attr(name) : py::object();
}

// Actions from an agent's reply: k integers in [0, m).
void copy_actions(const py::object& reply, int k, int m, std::span<int> out, const char* what) {
  const auto a = integer_array(reply, what);
  if (a.size() != k)
    throw InputError(std::string(what) + " returned " + std::to_string(a.size()) + " actions for " +
                     std::to_string(k) + " observations");
  for (int i = 0; i < k; ++i) {
    const int64_t v = a.data()[i];
    if (v < 0 || v >= m)
      throw InputError(std::string(what) + " returned action " + std::to_string(v) + "; expected 0 to " +
                       std::to_string(m - 1));
    out[static_cast<size_t>(i)] = static_cast<int>(v);
  }
}

// The agent's act()/greedy() as a Policy; its data is kind "python" (not rebuildable outside the run).
class AgentPolicy final : public Policy {
 public:
  AgentPolicy(std::shared_ptr<py::object> agent, std::string name, int num_actions, int obs_dim)
      : agent_(std::move(agent)), name_(std::move(name)), m_(num_actions), d_(obs_dim) {}
  ~AgentPolicy() override {
    py::gil_scoped_acquire gil;
    agent_.reset();
  }
  int num_actions() const override { return m_; }
  int act(std::span<const double> obs, Rng& rng, std::span<double>) const override {
    py::gil_scoped_acquire gil;
    int a = 0;
    respond(one(obs), 1, [&](int) { return rng.uniform(); }, false, {&a, 1});
    return a;
  }
  int mode(std::span<const double> obs, std::span<double>) const override {
    py::gil_scoped_acquire gil;
    int a = 0;
    respond(one(obs), 1, {}, true, {&a, 1});
    return a;
  }
  bool act_block(const ObservationBlock& obs, std::span<Rng> rngs, bool mode, std::span<int> actions,
                 std::span<double>) const override {
    py::gil_scoped_acquire gil;
    py::array_t<double> block({static_cast<py::ssize_t>(obs.count), static_cast<py::ssize_t>(d_)});
    auto b = block.mutable_unchecked<2>();
    for (int i = 0; i < obs.count; ++i)
      for (int c = 0; c < d_; ++c) b(i, c) = obs.rows[static_cast<size_t>(c)][i];
    respond(block, obs.count, [&](int i) { return rngs[static_cast<size_t>(i)].uniform(); }, mode, actions);
    return true;
  }
  PolicyData data() const override { return {kPythonPolicyKind, {{"agent", name_}}, {}}; }
  std::unique_ptr<Policy> clone() const override {
    py::gil_scoped_acquire gil;
    return std::make_unique<AgentPolicy>(std::make_shared<py::object>(*agent_), name_, m_, d_);
  }

 private:
  // one observation as a 1 x d block (the GIL is held)
  py::array_t<double> one(std::span<const double> obs) const {
    py::array_t<double> block({py::ssize_t{1}, static_cast<py::ssize_t>(d_)});
    std::copy(obs.begin(), obs.end(), block.mutable_data());
    return block;
  }
  // the agent's actions for `block` (count x d): greedy(obs), or act(obs, u) with u_i = uniform(i)
  void respond(const py::array_t<double>& block, int count, const std::function<double(int)>& uniform, bool mode,
               std::span<int> actions) const {
    if (mode) {
      const py::object greedy = attribute(*agent_, "greedy");
      if (!greedy) throw InputError("eval_greedy = true needs the agent's greedy(obs); agent " + name_ + " has none");
      copy_actions(greedy(block), count, m_, actions, "agent.greedy");
      return;
    }
    py::array_t<double> u(count);
    for (int i = 0; i < count; ++i) u.mutable_data()[i] = uniform(i);
    copy_actions(agent_->attr("act")(block, u), count, m_, actions, "agent.act");
  }

  std::shared_ptr<py::object> agent_;
  std::string name_;
  int m_, d_;
};

// A policy of kind "python" read back from a file: it cannot act (the agent object is gone).
class RecordedAgentPolicy final : public Policy {
 public:
  RecordedAgentPolicy(PolicyData data, int m) : data_(std::move(data)), m_(m) {}
  int num_actions() const override { return m_; }
  int act(std::span<const double>, Rng&, std::span<double>) const override { refuse(); }
  int mode(std::span<const double>, std::span<double>) const override { refuse(); }
  PolicyData data() const override { return data_; }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<RecordedAgentPolicy>(*this); }

 private:
  [[noreturn]] void refuse() const {
    const auto it = data_.settings.find("agent");
    throw InputError("the policy of the Python agent '" + (it == data_.settings.end() ? std::string("?") : it->second) +
                     "' acts only inside cipg.benchmark; give the agent a policy() of a registered kind (e.g. gibbs) "
                     "to render or roll it out");
  }
  PolicyData data_;
  int m_;
};

PolicyData policy_data_of(const py::handle& reply) {
  if (!py::isinstance<py::dict>(reply))
    throw InputError("agent.policy() must return a dict {\"kind\": ..., \"arrays\": {...}, \"settings\": {...}}");
  const py::dict d = py::reinterpret_borrow<py::dict>(reply);
  PolicyData p;
  if (!d.contains("kind")) throw InputError("agent.policy() returned no 'kind'");
  p.kind = py::str(d["kind"]);
  if (d.contains("settings"))
    for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(d["settings"])) p.settings[py::str(k)] = py::str(v);
  if (d.contains("arrays"))
    for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(d["arrays"])) {
      const auto a = real_array(v, "agent.policy() array '" + std::string(py::str(k)) + "'");
      if (a.ndim() != 2) throw InputError("agent.policy() array '" + std::string(py::str(k)) + "' must be 2-D");
      Eigen::MatrixXd m(a.shape(0), a.shape(1));
      for (py::ssize_t r = 0; r < a.shape(0); ++r)
        for (py::ssize_t c = 0; c < a.shape(1); ++c) m(r, c) = a.at(r, c);
      p.arrays.emplace_back(py::str(k), std::move(m));
    }
  return p;
}

// One run's Python agent as an Algorithm.
class AgentAlgorithm final : public Algorithm {
 public:
  AgentAlgorithm(const AlgorithmSetup& setup, const AgentParams& params, const std::string& name)
      : setup_(setup), name_(name) {
    py::gil_scoped_acquire gil;
    const std::shared_ptr<AgentFactory> f = factory_of(name);
    py::dict info;
    info["num_actions"] = setup.shape.num_actions;
    info["observation_dim"] = setup.shape.observation_dim;
    info["state_dim"] = setup.shape.state_dim;
    info["samples_per_iteration"] = setup.protocol.samples_per_iteration;
    info["gamma"] = setup.protocol.gamma;
    if (setup.env) {
      info["action_names"] = setup.env->action_names;
      info["observation_names"] = setup.env->observation.names;
    }
    py::dict p;
    for (const auto& [k, v] : params.values) p[py::str(k)] = v;
    info["params"] = p;
    // checked before the member holds it: a throwing constructor destroys its members after the
    // GIL guard above, so the agent must be released here, under the GIL
    py::object agent = f->factory(info);
    if (!py::hasattr(agent, "train_iteration"))
      throw InputError("agent " + name + " has no train_iteration(sampler)");
    uses_kind_ = py::hasattr(agent, "policy");
    if (!uses_kind_ && !py::hasattr(agent, "act"))
      throw InputError("agent " + name + " has neither act(obs, u) nor policy()");
    agent_ = std::make_shared<py::object>(std::move(agent));
    policy_ = std::make_unique<AgentPolicy>(agent_, name, setup.shape.num_actions, setup.shape.observation_dim);
    refresh_policy();
  }
  ~AgentAlgorithm() override {
    py::gil_scoped_acquire gil;
    policy_.reset();
    kind_policy_.reset();
    agent_.reset();
  }

  bool train_iteration(Environment& env, const FeatureMap&, Rng& rng) override {
    if (fault_) return false;
    py::gil_scoped_acquire gil;
    auto sampler = std::make_shared<Sampler>(env, rng, setup_.protocol.samples_per_iteration);
    const py::object reply = agent_->attr("train_iteration")(py::cast(sampler));
    sampler->close();
    samples_ += sampler->used();
    ++iterations_;
    if (!reply.is_none() && !py::bool_(reply)) {  // the agent says it failed
      NumericalFault f;
      f.kind = NumericalFault::Kind::kNonFinite;
      f.sample = sampler->used();
      f.step = "python agent";
      fault_ = {f, iterations_, "agent"};
      return false;
    }
    refresh_policy();
    return true;
  }
  const Policy& policy() const override { return kind_policy_ ? *kind_policy_ : *policy_; }
  long long total_samples() const override { return samples_; }

 private:
  void refresh_policy() {  // agent.policy(): a registered kind, evaluated by cipg itself
    if (!uses_kind_) return;
    PolicyContext context;
    context.env = setup_.env;
    context.features = setup_.features;
    kind_policy_ = make_policy(policy_data_of(agent_->attr("policy")()), context);
  }

  AlgorithmSetup setup_;
  std::string name_;
  std::shared_ptr<py::object> agent_;
  bool uses_kind_ = false;
  std::unique_ptr<AgentPolicy> policy_;
  std::unique_ptr<Policy> kind_policy_;
  long long samples_ = 0;
  int iterations_ = 0;
};

// Registers (once per name) the algorithm entry "py-<name>" whose learners call the current factory.
std::string register_agent(const std::string& name, const py::object& factory, const AgentParams& defaults) {
  const std::string algorithm = "py-" + name;
  {
    std::lock_guard<std::mutex> g(g_factories_lock);
    auto& f = g_factories[algorithm];
    if (!f) f = std::make_shared<AgentFactory>();
    f->factory = factory;
    f->defaults = defaults;
  }
  for (const auto& e : algorithm_registry())
    if (e.name == algorithm) return algorithm;
  AlgorithmEntry e;
  e.name = algorithm;
  e.summary = "the Python agent " + name + " (cipg.benchmark)";
  e.defaults = [algorithm] { return AlgorithmOptions(factory_of(algorithm)->defaults); };
  e.make = [algorithm](const AlgorithmSetup& setup) -> std::unique_ptr<Algorithm> {
    return std::make_unique<AgentAlgorithm>(setup, setup.options.as<AgentParams>(), algorithm);
  };
  register_algorithm(std::move(e));
  return algorithm;
}

// SIGINT/SIGTERM go to cipg's clean stop while the runs run; Python's handlers come back after.
class InterruptScope {
 public:
  InterruptScope() {
    sigaction(SIGINT, nullptr, &old_int_);
    sigaction(SIGTERM, nullptr, &old_term_);
    detail::g_interrupt_requested.store(false);
    install_interrupt_handlers();
  }
  ~InterruptScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    detail::g_interrupt_requested.store(false);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

py::dict run_agent(const std::string& task, const std::string& backend, const std::string& name,
                   const py::object& factory, const py::dict& params, const py::dict& overrides, const std::string& out,
                   bool resume, int threads, bool progress, bool figures) {
  AgentParams defaults;
  for (const auto& [k, v] : params) {
    const std::string key = py::str(k);
    if (!py::isinstance<py::float_>(v) && !py::isinstance<py::int_>(v))
      throw InputError("benchmark: params['" + key + "'] must be a number (an agent's parameters are reals)");
    defaults.values.emplace_back(key, v.cast<double>());
  }
  const std::string algorithm = register_agent(name, factory, defaults);
  const ExperimentSpec spec = make_experiment(task, backend, algorithm, {}, param_map(overrides));
  require_folder_kind(out, FolderKind::kRun, "benchmark");
  if (folder_kind(out) != FolderKind::kEmpty) {
    if (!resume)
      throw InputError("output folder '" + out + "' already holds results; pass resume=True to finish them, or choose another out");
    if (read_file(std::filesystem::path(out) / "config.toml", "config") != experiment_config_toml(spec))
      throw InputError("cannot resume into '" + out + "': its config.toml differs from this benchmark's configuration");
  }
  ensure_writable_directory(out, "output folder");
  const FolderLock lock(out);
  RunnerOptions ro;
  ro.threads = threads;
  ro.progress = progress;
  ro.label = "benchmark";
  JobsOutcome outcome;
  std::string cause;
  {
    InterruptScope signals;
    py::gil_scoped_release release;  // the runs take it back for every call into the agent
    outcome = execute_jobs({{spec, out}}, ro, /*resume=*/true, figures, /*keep_runs=*/false);
    cause = interrupt_cause();
  }
  py::dict result;
  result["out"] = out;
  result["algorithm"] = algorithm;
  result["complete"] = outcome.complete;
  result["computed"] = outcome.computed;
  result["reused"] = outcome.reused;
  result["diverged"] = outcome.diverged;
  result["warnings"] = outcome.warnings;
  if (!outcome.complete) {
    PyErr_SetString(PyExc_KeyboardInterrupt,
                    ("benchmark interrupted by " + (cause.empty() ? std::string("a signal") : cause) +
                     "; finished runs are kept in " + out + " (see STATUS); run it again with resume=True")
                        .c_str());
    throw py::error_already_set();
  }
  result["headline"] = experiment_headline(out);
  return result;
}

}  // namespace

void bind_benchmark(py::module_& m) {
  PolicyKindEntry kind;  // what a "python" policy file is: its agent's name, nothing to act with
  kind.name = kPythonPolicyKind;
  kind.summary = "a Python agent's act() (cipg.benchmark): recorded by name, acts only in its run";
  kind.make = [](const PolicyData& d, const PolicyContext& c) -> std::unique_ptr<Policy> {
    return std::make_unique<RecordedAgentPolicy>(d, c.env ? c.env->num_actions() : 0);
  };
  bool registered = false;
  for (const auto& e : policy_kind_registry()) registered = registered || e.name == kPythonPolicyKind;
  if (!registered) register_policy_kind(kind);

  py::class_<Sampler, std::shared_ptr<Sampler>>(m, "Sampler",
                                                "The protocol's training samples of one iteration (cipg.benchmark).")
      .def_property_readonly("remaining", &Sampler::remaining, "Samples left in this iteration.")
      .def_property_readonly("used", &Sampler::used, "Samples taken in this iteration.")
      .def("draw", &Sampler::draw, "A training state drawn i.i.d. (the paper's samples); its observation.")
      .def("reset", &Sampler::reset, "A start state of an episode; its observation.")
      .def("step", &Sampler::step, py::arg("action"),
           "One sample from the current state: (reward, next observation, terminated, truncated).")
      .def_property_readonly("rng", &Sampler::rng, py::return_value_policy::reference_internal,
                             "The run's training generator (cipg.Rng), seeded from the run's seed.");
  m.def("run_agent", &run_agent, py::arg("task"), py::arg("backend"), py::arg("name"), py::arg("factory"),
        py::arg("params"), py::arg("overrides"), py::arg("out"), py::arg("resume"), py::arg("threads"),
        py::arg("progress"), py::arg("figures"),
        "Runs a Python agent through a task's protocol into a result folder (see cipg.benchmark).");
}

}  // namespace cipg::python
