#pragma once
// The one algorithm interface of the suite, and the registry that names its implementations.
//
// An algorithm learns a policy (any registered policy kind; the paper's four learn a
// linear-softmax Gibbs policy over the task's features). The run engine owns
// the environment, the feature map and the training RNG, and calls train_iteration once per policy
// iteration; between iterations it evaluates policy() and records the critic's statistics. Any
// registered algorithm, the paper's four or one added by user code at run time, is driven the same
// way by the runner, the evaluation, the records, REPORT.md and sweeps. It receives the task
// protocol's ProtocolParams and its own parameters (AlgorithmOptions: a struct it declares in its
// registry entry, whose fields are experiment parameters like any other).

#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "algorithms/critic.h"
#include "algorithms/features.h"
#include "algorithms/policy.h"
#include "algorithms/policy_kind.h"
#include "core/params.h"
#include "core/rng.h"
#include "envs/environment.h"

namespace cipg {

/// The task protocol's parameters every algorithm receives (tasks/task.h supplies them).
struct ProtocolParams {
  int samples_per_iteration = 1000;  ///< m: samples (transitions) per iteration
  double gamma = 0.9;                ///< discount

  /// Registers the fields ("samples_per_iteration", "gamma") for listing, validation and assignment.
  void bind(ParamList& p);
};

/// An algorithm's own parameters: a plain parameter struct with `void bind(ParamList&)`, held by
/// value (copying an AlgorithmOptions copies the values). Each registered algorithm declares its
/// struct (AlgorithmEntry::defaults); the run engine binds it beside the protocol's parameters, so
/// `-s key=value`, config files, config.toml, sweeps and `cipg algorithms` see its fields.
class AlgorithmOptions {
 public:
  /// No parameters.
  AlgorithmOptions() = default;
  /// Holds `values`, a struct with `void bind(ParamList&)`.
  template <class Params>
  explicit AlgorithmOptions(Params values) : held_(std::make_unique<Held<Params>>(std::move(values))) {}
  AlgorithmOptions(const AlgorithmOptions& other) : held_(other.held_ ? other.held_->clone() : nullptr) {}
  AlgorithmOptions& operator=(const AlgorithmOptions& other) {
    if (this != &other) held_ = other.held_ ? other.held_->clone() : nullptr;
    return *this;
  }
  AlgorithmOptions(AlgorithmOptions&&) noexcept = default;
  AlgorithmOptions& operator=(AlgorithmOptions&&) noexcept = default;

  /// Registers the held struct's fields (nothing when there are none).
  void bind(ParamList& p) {
    if (held_) held_->bind(p);
  }
  /// The held struct; throws std::logic_error if it is not a `Params`.
  template <class Params>
  const Params& as() const {
    const auto* typed = dynamic_cast<const Held<Params>*>(held_.get());
    if (!typed) throw std::logic_error("AlgorithmOptions::as: the options hold another parameter struct");
    return typed->values;
  }
  /// The held struct, mutable; throws std::logic_error if it is not a `Params`.
  template <class Params>
  Params& as() {
    return const_cast<Params&>(std::as_const(*this).as<Params>());
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual std::unique_ptr<Base> clone() const = 0;
    virtual void bind(ParamList& p) = 0;
  };
  template <class Params>
  struct Held final : Base {
    explicit Held(Params v) : values(std::move(v)) {}
    std::unique_ptr<Base> clone() const override { return std::make_unique<Held>(values); }
    void bind(ParamList& p) override { values.bind(p); }
    Params values;
  };
  std::unique_ptr<Base> held_;
};

/// Where a run failed numerically.
struct RunFault {
  NumericalFault fault;    ///< kind, sample within the iteration, step, value
  int iteration = -1;      ///< 1-based iteration in which the fault happened
  std::string source;      ///< "critic" or "actor"

  /// True if a fault was recorded.
  explicit operator bool() const { return static_cast<bool>(fault); }
  /// One line: source, iteration and the fault's description.
  std::string describe() const;
};

/// Sizes an algorithm is built for.
struct AlgorithmShape {
  int num_features = 0;       ///< n = FeatureMap::dim()
  int num_actions = 0;        ///< m
  int state_dim = 0;          ///< EnvSpec::state.dim()
  int observation_dim = 0;    ///< EnvSpec::observation.dim()
};

/// The shape of a learner for an environment of `spec` with `features`.
AlgorithmShape algorithm_shape(const EnvSpec& spec, const FeatureMap& features);

/// Everything an algorithm is built from: the protocol, its own parameters, its sizes and the
/// task's feature map.
struct AlgorithmSetup {
  ProtocolParams protocol;
  AlgorithmOptions options;  ///< the algorithm's own parameters (its entry's struct)
  AlgorithmShape shape;
  std::shared_ptr<const FeatureMap> features;  ///< the task's features (shape.num_features of them)
  const EnvSpec* env = nullptr;  ///< the training environment's description (valid while the learner lives)
};

/// Seeds `env` from a run seed and returns the run's training RNG: the two streams the run
/// engine derives (environment: derive_seed(seed, 2), training: derive_seed(seed, 1)).
Rng training_streams(uint64_t seed, Environment& env);

/// One learner. Implementations allocate nothing per sample once built.
class Algorithm {
 public:
  virtual ~Algorithm() = default;

  /// Trains one policy iteration on `env` with `features` and the training RNG `rng`; returns false
  /// and records fault() on a numerical fault (it is not called again), or returns false without a
  /// fault when it stopped early because interrupt_requested() (core/interrupt.h) became true.
  virtual bool train_iteration(Environment& env, const FeatureMap& features, Rng& rng) = 0;
  /// The policy to evaluate and save: any registered policy kind (algorithms/policy_kind.h); the
  /// paper's four learn the Gibbs kind, pi(a|s) = softmax_a(phi(s)^T U) (algorithms/gibbs_kind.h).
  virtual const Policy& policy() const = 0;
  /// The critic, if the algorithm has one (its value estimates and weight norm are recorded).
  virtual const Critic* critic() const { return nullptr; }
  /// Training samples consumed so far.
  virtual long long total_samples() const = 0;
  /// The recorded fault, if any.
  const RunFault& fault() const { return fault_; }

 protected:
  RunFault fault_;
};

/// One registered algorithm.
struct AlgorithmEntry {
  std::string name;      ///< what `--algorithm` takes
  std::string summary;   ///< one line for listings
  double cost_per_feature = 0;  ///< per-sample cost beyond one step, per feature (scheduler's estimate)
  /// Its own parameters with their defaults (empty: none); a task's protocol may set some by name.
  std::function<AlgorithmOptions()> defaults;
  /// Builds the learner; setup.options holds the struct `defaults` returns, with values assigned.
  std::function<std::unique_ptr<Algorithm>(const AlgorithmSetup& setup)> make;
};

/// An entry whose own parameters are the struct `Params` (with `void bind(ParamList&)`, defaults
/// `defaults`) and whose learner `make(setup, params)` builds from the setup and those values.
template <class Params, class Make>
AlgorithmEntry algorithm_entry(std::string name, std::string summary, Make make, Params defaults = {}) {
  AlgorithmEntry e;
  e.name = std::move(name);
  e.summary = std::move(summary);
  e.defaults = [defaults] { return AlgorithmOptions(defaults); };
  e.make = [make](const AlgorithmSetup& setup) -> std::unique_ptr<Algorithm> {
    return make(setup, setup.options.as<Params>());
  };
  return e;
}

/// The parameter specifications of `entry`'s own parameters with their defaults.
std::vector<ParamSpec> algorithm_param_specs(const AlgorithmEntry& entry);

/// Every registered algorithm, in registration order (the paper's four first); references stay valid.
const std::deque<AlgorithmEntry>& algorithm_registry();
/// Adds an algorithm; throws std::invalid_argument if the name is taken or empty. Register before
/// running experiments (the registry is not locked against concurrent registration).
void register_algorithm(AlgorithmEntry entry);
/// The entry named `name`; an unknown name is an InputError listing the valid ones.
const AlgorithmEntry& find_algorithm(std::string_view name);
/// Registered algorithm names, in registration order.
std::vector<std::string> algorithm_names();

}  // namespace cipg
