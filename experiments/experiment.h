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

namespace cipg {

/// The evaluation protocol's parameters.
struct EvaluationParams {
  int episodes = 100;   ///< episodes per evaluation (task protocol)
  bool greedy = false;  ///< OPEN (evaluation policy): stochastic Gibbs (default) or greedy
  int max_steps = 0;    ///< episode step limit; 0 = the environment's (task protocol)
  bool batched = true;  ///< run the episodes as one SIMD batch where the environment has one (docs/determinism.md)

  /// Registers the fields ("eval_episodes", "eval_greedy", "eval_max_steps", "eval_batched").
  void bind(ParamList& p);
};

/// Everything that defines an experiment; make_experiment fills in the task's protocol.
struct ExperimentSpec {
  std::string env;  ///< the environment id (a task of tasks/task.h)
  std::string backend = "analytic";
  std::string algorithm = "cipg-rrc";
  ParamMap env_params;      ///< environment parameters (validated by the registry)
  int runs = 20;            ///< independent runs [paper]
  int iterations = 20;      ///< policy iterations per run (task protocol)
  unsigned long long seed = 1;  ///< master seed; run r uses derive_seed(seed, env, r)
  AlgorithmParams algorithm_params;
  FeatureLayout features;   ///< the task's layout; its named width and scales are parameters
  EvaluationParams evaluation;

  /// Registers runs, iterations, seed and every algorithm, critic, feature and evaluation parameter.
  void bind(ParamList& p);
  /// A short name "<env>-<backend>-<algorithm>".
  std::string name() const;
};

/// The experiment of `algorithm` on `env` under the task's protocol (iterations, m, gamma, beta_c,
/// xi, evaluation); `overrides` (parameter name -> text) are applied on top. Throws InputError on
/// unknown names or bad values.
ExperimentSpec make_experiment(const std::string& env, const std::string& backend, const std::string& algorithm,
                               const ParamMap& env_params = {}, const ParamMap& overrides = {});

/// The environment parameters of the evaluation episodes: env_params with eval_max_steps, if set,
/// as max_episode_steps.
ParamMap evaluation_env_params(const ExperimentSpec& spec);

/// Metrics after one iteration (iteration 0 = the initial policy). Fields that do not apply to an
/// environment are NaN (episode metrics on the chain, value errors elsewhere).
struct IterationMetrics {
  int iteration = 0;
  long long samples = 0;        ///< training samples consumed so far
  double mean_steps = 0;        ///< evaluation: mean episode length
  double success_rate = 0;      ///< evaluation: fraction of successful episodes
  double mse_vstar = 0;         ///< exact-model tasks: mean over states of (V_hat - V*)^2
  double mse_vpi = 0;           ///< exact-model tasks: mean over states of (V_hat - V^{pi_u})^2
  double theta_norm = 0;        ///< ||theta|| of the critic
  double u_norm = 0;            ///< ||u|| of the actor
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
  Eigen::MatrixXd final_policy;    ///< U (n x m) after the last completed iteration
};

/// Seed of run `run` of an experiment: shared by every algorithm (common random numbers).
unsigned long long run_seed(const ExperimentSpec& spec, int run);

/// Called with the metrics of each evaluated iteration (0, the initial policy, first) as soon as
/// they are known; for progress displays and live logs (they change nothing of the run).
using IterationObserver = std::function<void(const IterationMetrics&)>;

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
