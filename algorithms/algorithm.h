#pragma once
// The one algorithm interface of the suite, and the registry that names its implementations.
//
// An algorithm learns a linear-softmax (Gibbs) policy over a task's features. The run engine owns
// the environment, the feature map and the training RNG, and calls train_iteration once per policy
// iteration; between iterations it evaluates policy() and records the critic's statistics. Any
// registered algorithm, the paper's four or one added by user code at run time, is driven the same
// way by the runner, the evaluation, the records, REPORT.md and sweeps.

#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "algorithms/critic.h"
#include "algorithms/features.h"
#include "algorithms/policy.h"
#include "core/params.h"
#include "core/rng.h"
#include "envs/environment.h"

namespace cipg {

/// Parameters every registered algorithm receives; each uses the ones it needs, and the task's
/// protocol supplies samples_per_iteration, gamma, beta_c and xi.
struct AlgorithmParams {
  enum class PsiPolicy { kCurrent, kBehaviour };
  enum class BetaClock { kSample, kIteration, kRestart };
  enum class Sampling { kIid, kTrajectory };
  int samples_per_iteration = 1000;  ///< m: samples (transitions) per iteration (task protocol)
  double gamma = 0.9;                ///< discount (task protocol)
  double beta0 = 0.1;                ///< actor step-size scale [paper]
  double beta_c = 100;               ///< actor step-size constant (task protocol)
  PsiPolicy psi_policy = PsiPolicy::kCurrent;  ///< OPEN (psi policy): psi at u (Alg. 1) or at u_b
  /// What t counts in beta_t: samples (the default, never reset), completed iterations (the step
  /// size is then constant within an iteration) or samples since the iteration began (restarted
  /// with the critic at every iteration). Eq. 30 is garbled; OPEN (docs/reading.md).
  BetaClock beta_clock = BetaClock::kSample;
  /// Where the samples' states come from: i.i.d. draws from the environment's training
  /// distribution (the paper's, default: sample_state, set_state, one step), or consecutive steps
  /// of episodes from the start distribution (reset, then s <- s' after each step; a new episode
  /// after termination, truncation at the environment's step limit, trajectory_length steps, and
  /// at the start of every iteration).
  Sampling sampling = Sampling::kIid;
  /// With sampling = trajectory: steps after which a trajectory is cut and a new episode starts
  /// (0: only termination or the environment's own step limit end it). Ignored for i.i.d. samples.
  int trajectory_length = 0;
  CriticParams critic;               ///< xi and the critics' options (xi from the task protocol)

  /// Registers the fields for listing, validation and assignment.
  void bind(ParamList& p);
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
  /// The policy to evaluate and save: pi(a|s) = softmax_a(phi(s)^T U).
  virtual const GibbsPolicy& policy() const = 0;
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
  double default_xi = 1e-4;  ///< critic_xi when the task's protocol names none for this algorithm
  double cost_per_feature = 0;  ///< per-sample cost beyond one step, per feature (scheduler's estimate)
  /// Builds the learner for `params` and `shape`.
  std::function<std::unique_ptr<Algorithm>(const AlgorithmParams& params, const AlgorithmShape& shape)> make;
};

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
