#pragma once
// The task table: one entry per problem, holding everything about the problem that is not about an
// engine: its protocol (samples, iterations, gamma, beta_c, xi per algorithm, evaluation), its
// feature layout, the metrics it reports, the backends it has and its cost for the scheduler.
//
// An environment id names a task; the (environment, backend) pairs of envs/registry.h are the
// engines that simulate it. User code adds a problem with register_environment (one entry per
// backend) and register_task, without editing cipg's files (docs/extending.md).

#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "algorithms/algorithm.h"
#include "algorithms/features.h"
#include "core/params.h"
#include "envs/environment.h"

namespace cipg {

/// The experimental protocol of a task: the paper's where the paper gives one. samples and gamma
/// reach every algorithm (ProtocolParams); beta_c and xi are set on the algorithms whose own
/// parameters have those names (`beta_c`, `critic_xi`: the actor-critics).
struct TaskProtocol {
  int samples_per_iteration = 1000;  ///< m: i.i.d. training samples per iteration
  int iterations = 20;               ///< policy iterations per run
  double gamma = 0.9;                ///< discount
  double beta_c = 100;               ///< actor step-size constant (samples), for algorithms with `beta_c`
  /// critic_xi per algorithm name; an algorithm not listed keeps its own default.
  std::vector<std::pair<std::string, double>> xi;
  int eval_episodes = 100;           ///< evaluation episodes per iteration (the one default)
  int eval_max_steps = 0;            ///< evaluation episode limit; 0 = the environment's
};

/// Errors of a critic's values against the exact ones, for tasks with an exact model.
struct ValueErrors {
  double mse_vstar = 0;                     ///< mean over states of (V_hat - V*)^2
  double mse_vpi = 0;                       ///< mean over states of (V_hat - V^pi)^2
  std::vector<double> action0_probability;  ///< pi(action 0 | s) per state
};

/// Relative cost of a task's runs, for the scheduler and progress estimates.
struct TaskCost {
  double features = 12;     ///< n used in the per-sample cost (RRC's update is O(n^2))
  double eval_steps = 0;    ///< typical evaluation episode length (0: no episodes are evaluated)
};

/// How the task is offered to Python users through Gymnasium's registry (python/cipg/registration.py,
/// docs/python.md): one registered id per backend, "cipg/<Name><Backend>-vN" ("cipg/CartPole-v1",
/// "cipg/CartPoleBullet-v1"; no backend for the analytic model).
struct GymnasiumRegistration {
  /// "Name-vN". With `exact`, Gymnasium's own id of the environment the analytic model is; otherwise
  /// a name Gymnasium does not use. Empty: the environment id in CamelCase with "-v0".
  std::string name;
  /// The analytic model is Gymnasium's environment `name`: same dynamics, rewards, termination and
  /// step limit (Python gives it float32 observations by default, on every backend, as Gymnasium does).
  bool exact = false;
  /// Gymnasium's reward_threshold: the mean episode return at which the task counts as solved;
  /// NaN where the task defines none.
  double reward_threshold = std::numeric_limits<double>::quiet_NaN();
  /// Frames per second at which rendered episodes play (Gymnasium's metadata["render_fps"]).
  int render_fps = 30;
};

/// One problem.
struct Task {
  std::string id;                     ///< the environment id
  std::string title;                  ///< one line for listings and reports
  TaskProtocol protocol;
  /// Further algorithm parameters of the protocol by their `-s` names (e.g. {"sampling",
  /// "trajectory"}), applied before xi to every algorithm that has a parameter of that name;
  /// `-s` on the command line still overrides them. Empty for the paper's tasks. (Not in
  /// TaskProtocol, whose aggregate initialisers list every field.)
  ParamMap algorithm_settings;
  FeatureLayout features;
  /// What it reports per iteration (names from experiments/metrics.h: mean_steps, success_rate,
  /// mean_return, mse_vstar, mse_vpi). Evaluation episodes run only for a task that reports one of
  /// the first three; success_rate only for an environment with a goal (EnvSpec::goal).
  std::vector<std::string> metrics;
  TaskCost cost;
  bool paper = false;                 ///< part of the paper's experiments (cipg reproduce runs it)
  std::string physics_backend;        ///< the backend `reproduce --backend physics` adds ("" = none)
  GymnasiumRegistration gymnasium;    ///< its ids and metadata in Gymnasium's registry (Python)
  /// Exact value errors of `critic` and `policy` on `env` (empty where no exact model exists).
  /// (`policy` is the learner's; mse_vpi and action0_probability need its probabilities().)
  std::function<ValueErrors(const Environment& env, const FeatureMap& features, const Critic& critic,
                            const Policy& policy, double gamma)>
      value_errors;
  /// A rule on the protocol's parameters beyond their ranges; returns an error text or "".
  std::function<std::string(const ProtocolParams& protocol)> check_params;

  /// The protocol's samples and gamma.
  ProtocolParams protocol_params() const;
  /// The own parameters of `algorithm` under this protocol: its defaults, then beta_c, the
  /// algorithm settings and xi wherever it has parameters of those names.
  AlgorithmOptions algorithm_options(const AlgorithmEntry& algorithm) const;
  /// The registered backends of this task's environment.
  std::vector<std::string> backends() const;
  /// True if the task reports metric `name`.
  bool reports(std::string_view name) const;
};

/// Every registered task, in listing order (references stay valid).
const std::deque<Task>& task_registry();
/// Adds a task; throws std::invalid_argument if its id is taken or empty. Register before running
/// experiments, and register its environment's backends with register_environment.
void register_task(Task task);
/// The task of environment `id`; an unknown id is an InputError listing the valid ones.
const Task& find_task(std::string_view id);
/// The feature map of the task of `spec.id` with the task's default layout.
std::unique_ptr<FeatureMap> make_task_features(const EnvSpec& spec);
/// The setup of `algorithm` under the protocol of `task` for an environment of `spec` with the
/// task's `features`; change its fields, then build the learner with algorithm.make(setup).
AlgorithmSetup task_algorithm_setup(const AlgorithmEntry& algorithm, const Task& task, const EnvSpec& spec,
                                    std::shared_ptr<const FeatureMap> features);

/// Ids of the tasks that are part of the paper's experiments, in listing order.
std::vector<std::string> paper_task_ids();

}  // namespace cipg
