#include "experiments/experiment.h"

#include <time.h>

#include <cmath>
#include <limits>

#include "algorithms/evaluation.h"
#include "core/error.h"
#include "envs/chain_walk.h"
#include "envs/registry.h"

namespace cipg {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr uint64_t kEvalStream = 3;

uint64_t hash_text(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

int paper_iterations(const std::string& env) {
  if (env == "pendulum") return 30;
  return 20;
}

}  // namespace

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void EvaluationParams::bind(ParamList& p) {
  p.integer("eval_episodes", episodes, "episodes", "evaluation episodes per iteration", {0, 1e7});
  p.boolean("eval_greedy", greedy, "evaluate the greedy policy instead of the stochastic Gibbs policy (OPEN)");
  p.integer("eval_max_steps", max_steps, "steps", "evaluation episode limit; 0 = the environment's", {0, 1e8});
}

void ExperimentSpec::bind(ParamList& p) {
  p.integer("runs", runs, "", "independent runs", {1, 1e6});
  p.integer("iterations", iterations, "", "policy iterations per run", {0, 1e6});
  p.unsigned64("seed", seed, "master seed");
  algorithm_params.bind(p);
  features.bind(p);
  evaluation.bind(p);
}

std::string ExperimentSpec::name() const { return env + "-" + backend + "-" + algorithm; }

ExperimentSpec make_experiment(const std::string& env, const std::string& backend, const std::string& algorithm,
                               const ParamMap& env_params, const ParamMap& overrides) {
  ExperimentSpec spec;
  spec.env = env;
  spec.backend = backend;
  spec.algorithm = algorithm;
  const AlgorithmKind kind = parse_algorithm_kind(algorithm);
  find_environment(env, backend);  // validates id and backend
  spec.env_params = env_params;
  spec.iterations = paper_iterations(env);
  spec.algorithm_params = paper_algorithm_params(kind, env);
  ParamList list;
  spec.bind(list);
  list.apply(overrides, "experiment " + spec.name());
  require_input(env != "chain" || spec.algorithm_params.gamma < 1,
                "experiment " + spec.name() + ": gamma = 1 is invalid on the chain (it never terminates, so V* and "
                "V^pi are undefined); expected gamma in [0, 1)");
  // validate the environment, evaluation and feature parameters now, not in a worker thread
  const auto train_env = make_environment(env, backend, env_params);
  make_environment(env, backend, evaluation_env_params(spec));
  make_feature_map(train_env->spec(), spec.features);
  return spec;
}

ParamMap evaluation_env_params(const ExperimentSpec& spec) {
  ParamMap params = spec.env_params;
  if (spec.evaluation.max_steps > 0) params["max_episode_steps"] = std::to_string(spec.evaluation.max_steps);
  return params;
}

unsigned long long run_seed(const ExperimentSpec& spec, int run) {
  return derive_seed(spec.seed, hash_text(spec.env), static_cast<uint64_t>(run));
}

namespace {

void chain_metrics(const ChainWalk& chain, const FeatureMap& features, const ActorCritic& ac, double gamma,
                   IterationMetrics& m) {
  const ChainTabular model = chain.tabular();
  const int n = chain.params().num_states;
  const Eigen::VectorXd vstar = chain_optimal_value(model, gamma);
  Eigen::VectorXd v_hat(n), left(n), phi(features.dim()), probs(2);
  for (int s = 1; s <= n; ++s) {
    const double obs = s;
    features.compute({&obs, 1}, phi);
    v_hat(s - 1) = ac.critic().value(phi);
    ac.policy().probabilities(phi, probs);
    left(s - 1) = probs(kChainLeft);
  }
  const Eigen::VectorXd vpi = chain_policy_value(model, left, gamma);
  m.mse_vstar = (v_hat - vstar).squaredNorm() / n;
  m.mse_vpi = (v_hat - vpi).squaredNorm() / n;
  m.left_probability.assign(left.data(), left.data() + n);
}

}  // namespace

RunResult run_experiment(const ExperimentSpec& spec, int run, const std::function<bool()>& keep_going, bool* complete,
                         const std::function<void(int)>& on_iteration) {
  RunResult result;
  result.run = run;
  result.seed = run_seed(spec, run);
  auto train_env = make_environment(spec.env, spec.backend, spec.env_params);
  const auto eval_env = make_environment(spec.env, spec.backend, evaluation_env_params(spec));
  const auto features = make_feature_map(train_env->spec(), spec.features);
  ActorCritic ac(parse_algorithm_kind(spec.algorithm), spec.algorithm_params, *train_env, *features, result.seed);
  const auto* chain = dynamic_cast<const ChainWalk*>(train_env.get());
  const bool episodic = eval_env->spec().goal != EnvSpec::Goal::kNone;

  auto evaluate = [&](int iteration) {
    const double t0 = thread_cpu_seconds();
    IterationMetrics m;
    m.iteration = iteration;
    m.samples = ac.total_samples();
    m.theta_norm = ac.critic().theta().norm();
    m.u_norm = ac.policy().parameters().norm();
    m.train_cpu_seconds = result.train_cpu_seconds;
    m.mean_steps = m.success_rate = m.mse_vstar = m.mse_vpi = kNaN;
    if (episodic && spec.evaluation.episodes > 0) {
      const EpisodeStats st = evaluate_policy(*eval_env, *features, ac.policy(), spec.evaluation.episodes,
                                              derive_seed(result.seed, kEvalStream, static_cast<uint64_t>(iteration)),
                                              spec.evaluation.greedy);
      m.mean_steps = st.mean_steps;
      m.success_rate = st.success_rate;
    }
    if (chain) chain_metrics(*chain, *features, ac, spec.algorithm_params.gamma, m);
    result.iterations.push_back(std::move(m));
    result.eval_cpu_seconds += thread_cpu_seconds() - t0;
  };

  evaluate(0);
  Eigen::MatrixXd last_completed_policy = ac.policy().parameters();
  bool finished = true;
  for (int it = 1; it <= spec.iterations; ++it) {
    if (keep_going && !keep_going()) {
      finished = false;
      break;
    }
    const double t0 = thread_cpu_seconds();
    const bool ok = ac.run_iteration();
    result.train_cpu_seconds += thread_cpu_seconds() - t0;
    if (!ok) {
      result.diverged = true;
      result.fault = ac.fault();
      result.fault_text = ac.fault().describe();
      break;
    }
    last_completed_policy = ac.policy().parameters();
    evaluate(it);
    if (on_iteration) on_iteration(it);
  }
  result.final_policy = std::move(last_completed_policy);  // a diverged iteration's U may be non-finite
  if (complete) *complete = finished;
  return result;
}

}  // namespace cipg
