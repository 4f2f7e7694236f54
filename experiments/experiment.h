#pragma once
// One experiment = one algorithm on one environment/backend, repeated over independent runs,
// evaluated after every iteration with the paper's protocol (docs/algorithms.md, docs/reproduction.md).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "algorithms/algorithm.h"
#include "algorithms/features.h"
#include "core/params.h"
#include "envs/registry.h"
#include "tasks/task.h"

namespace cipg {

/// The evaluation protocol's parameters.
struct EvaluationParams {
  int episodes = 0;     ///< episodes per evaluation (make_experiment: the task protocol's)
  bool greedy = false;  ///< OPEN (evaluation policy): stochastic Gibbs (default) or greedy
  int max_steps = 0;    ///< episode step limit; 0 = the environment's (task protocol)
  bool batched = true;  ///< run the episodes as one SIMD batch where the environment has one (docs/determinism.md)

  /// Registers the fields ("eval_episodes", "eval_greedy", "eval_max_steps", "eval_batched").
  void bind(ParamList& p);
};

/// The registry entries an experiment's ids name: looked up once, by resolve_experiment, and
/// carried by the ExperimentSpec to every layer below (runner, budget, records, tables, sweeps).
/// They point into the registries, whose entries stay put once registration is over.
struct ExperimentEntries {
  const EnvironmentEntry* environment = nullptr;  ///< the (environment, backend) pair
  const Task* task = nullptr;                     ///< the environment id's task
  const AlgorithmEntry* algorithm = nullptr;
};

/// The entries of (env, backend) and `algorithm`; an unknown name is an InputError listing the valid ones.
ExperimentEntries resolve_experiment(std::string_view env, std::string_view backend, std::string_view algorithm);

/// Everything that defines an experiment; make_experiment fills in the task's protocol.
struct ExperimentSpec {
  std::string env;  ///< the environment id (a task of tasks/task.h)
  std::string backend = "analytic";
  std::string algorithm = "cipg-rrc";
  ExperimentEntries entries;  ///< what env, backend and algorithm name (set by make_experiment)
  ParamMap env_params;      ///< environment parameters (validated by the registry)
  int runs = 20;            ///< independent runs [paper]
  int iterations = 0;       ///< policy iterations per run (make_experiment: the task protocol's)
  unsigned long long seed = 1;  ///< master seed; run r uses derive_seed(seed, env, r)
  ProtocolParams protocol;  ///< samples and gamma (the task protocol's unless overridden)
  AlgorithmOptions algorithm_params;  ///< the algorithm's own parameters (its entry's struct)
  FeatureLayout features;   ///< the task's layout; its named width and scales are parameters
  EvaluationParams evaluation;

  /// Registers runs, iterations, seed, the protocol's parameters, the algorithm's own, and every
  /// feature and evaluation parameter.
  void bind(ParamList& p);
  /// A short name "<env>-<backend>-<algorithm>".
  std::string name() const;
  /// The task (entries.task; throws std::logic_error when the spec was not made by make_experiment).
  const Task& task() const;
  /// The (environment, backend) entry (likewise).
  const EnvironmentEntry& environment() const;
  /// The algorithm's entry (likewise).
  const AlgorithmEntry& algorithm_entry() const;
};

/// The experiment of `entries` under the task's protocol (iterations, m, gamma, beta_c, xi,
/// evaluation) with the algorithm's own defaults; `overrides` (parameter name -> text) are applied
/// on top. Throws InputError on unknown names (listing the valid ones) or bad values.
ExperimentSpec make_experiment(const ExperimentEntries& entries, const ParamMap& env_params = {},
                               const ParamMap& overrides = {});
/// The same for the ids `env`, `backend` and `algorithm` (resolve_experiment).
ExperimentSpec make_experiment(const std::string& env, const std::string& backend, const std::string& algorithm,
                               const ParamMap& env_params = {}, const ParamMap& overrides = {});
/// The experiment of `entries` with every parameter at its default (the task protocol's, the
/// algorithm's own): what its parameters are called and which values they take, before any
/// override is checked (config files, sweeps, --list-params). Without an algorithm entry it has
/// no algorithm parameters (a results reader that does not know the algorithm).
ExperimentSpec default_experiment(const ExperimentEntries& entries);

/// The environment parameters of the evaluation episodes: env_params with eval_max_steps, if set,
/// as max_episode_steps.
ParamMap evaluation_env_params(const ExperimentSpec& spec);

/// Metrics after one iteration (iteration 0 = the initial policy). Fields the task does not report
/// are NaN (episode metrics on the chain, success without a goal, value errors elsewhere).
struct IterationMetrics {
  int iteration = 0;
  long long samples = 0;        ///< training samples consumed so far
  double mean_steps = 0;        ///< evaluation: mean episode length
  double success_rate = 0;      ///< evaluation: fraction of successful episodes (tasks with a goal)
  double mean_return = 0;       ///< evaluation: mean undiscounted return of the episodes
  double mse_vstar = 0;         ///< exact-model tasks: mean over states of (V_hat - V*)^2
  double mse_vpi = 0;           ///< exact-model tasks: mean over states of (V_hat - V^{pi_u})^2
  double theta_norm = 0;        ///< ||theta|| of the critic
  double u_norm = 0;            ///< ||u|| of the actor (Policy::parameter_norm)
  double train_cpu_seconds = 0; ///< cumulative training CPU time of this run
  std::vector<double> left_probability;  ///< exact-model tasks: P(action 0 | s) per state (chain: left)
};

/// Outcome of one run.
struct RunResult {
  int run = 0;
  unsigned long long seed = 0;
  std::vector<IterationMetrics> iterations;  ///< 0..completed iterations
  bool diverged = false;
  RunFault fault;                  ///< the numerical fault when diverged
  std::string fault_text;          ///< fault.describe(), kept for reading results back
  double train_cpu_seconds = 0;
  double eval_cpu_seconds = 0;
  PolicyData final_policy;         ///< the policy after the last completed iteration (its kind and parameters)
};

/// Seed of run `run` of an experiment: shared by every algorithm (common random numbers).
unsigned long long run_seed(const ExperimentSpec& spec, int run);

/// Called with the metrics of each evaluated iteration (0, the initial policy, first) as soon as
/// they are known; for progress displays and live logs (they change nothing of the run).
using IterationObserver = std::function<void(const IterationMetrics&)>;

/// The environment `spec` trains on (its backend, env_params).
std::unique_ptr<Environment> make_training_environment(const ExperimentSpec& spec);
/// The environment `spec` evaluates on (evaluation_env_params).
std::unique_ptr<Environment> make_evaluation_environment(const ExperimentSpec& spec);

/// Runs run `run` of `spec`; `keep_going` is polled between iterations, and the interrupt flag
/// (core/interrupt.h) inside training and evaluation every 1024 samples or steps; either abandons
/// the run, which is then reported with fewer iterations and `complete` false. Evaluation episodes
/// of environments without a SIMD batch (the physics backends) are spread over `evaluation_threads`
/// threads; the results do not depend on it.
RunResult run_experiment(const ExperimentSpec& spec, int run, const std::function<bool()>& keep_going,
                         bool* complete = nullptr, const IterationObserver& on_iteration = {},
                         int evaluation_threads = 1);

/// Per-thread CPU time in seconds.
double thread_cpu_seconds();

}  // namespace cipg
