#include "experiments/experiment.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "algorithms/evaluation.h"
#include "core/error.h"
#include "core/hash.h"
#include "envs/registry.h"
#include "tasks/task.h"

namespace cipg {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr uint64_t kEvalStream = 3;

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
  p.boolean("eval_batched", batched,
            "run evaluation episodes as SIMD batches (analytic car, pendulum, cart-pole); false = one at a time");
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
  const AlgorithmEntry& entry = find_algorithm(algorithm);
  find_environment(env, backend);  // validates id and backend
  const Task& task = find_task(env);
  spec.env_params = env_params;
  spec.iterations = task.protocol.iterations;
  spec.algorithm_params = task.algorithm_params(entry);
  spec.evaluation.episodes = task.protocol.eval_episodes;
  spec.evaluation.max_steps = task.protocol.eval_max_steps;
  spec.features = task.features;
  ParamList list;
  spec.bind(list);
  list.apply(overrides, "experiment " + spec.name());
  if (task.check_params) {
    const std::string error = task.check_params(spec.algorithm_params);
    require_input(error.empty(), "experiment " + spec.name() + ": " + error);
  }
  // validate the environment, evaluation and feature parameters now, not in a worker thread
  const auto train_env = make_environment(env, backend, env_params);
  make_environment(env, backend, evaluation_env_params(spec));
  make_feature_map(spec.features, train_env->spec());
  return spec;
}

ParamMap evaluation_env_params(const ExperimentSpec& spec) {
  ParamMap params = spec.env_params;
  if (spec.evaluation.max_steps > 0) params["max_episode_steps"] = std::to_string(spec.evaluation.max_steps);
  return params;
}

unsigned long long run_seed(const ExperimentSpec& spec, int run) {
  return derive_seed(spec.seed, fnv1a(spec.env), static_cast<uint64_t>(run));
}

RunResult run_experiment(const ExperimentSpec& spec, int run, const std::function<bool()>& keep_going, bool* complete,
                         const IterationObserver& on_iteration, int evaluation_threads) {
  RunResult result;
  result.run = run;
  result.seed = run_seed(spec, run);
  auto train_env = make_environment(spec.env, spec.backend, spec.env_params);
  const auto eval_env = make_environment(spec.env, spec.backend, evaluation_env_params(spec));
  const auto features = make_feature_map(spec.features, train_env->spec());
  const Task& task = find_task(spec.env);
  const EnvSpec& env_spec = train_env->spec();
  const auto algorithm = find_algorithm(spec.algorithm).make(spec.algorithm_params, algorithm_shape(env_spec, *features));
  Rng train_rng = training_streams(result.seed, *train_env);
  const bool episodic = eval_env->spec().goal != EnvSpec::Goal::kNone;
  EvaluationOptions eval_options;
  eval_options.batched = spec.evaluation.batched;
  eval_options.threads = std::max(1, evaluation_threads);
  eval_options.make_environment = [&spec] {
    return make_environment(spec.env, spec.backend, evaluation_env_params(spec));
  };
  PolicyEvaluator evaluator(*eval_env, *features, eval_options);

  bool interrupted = false;  // an evaluation or training iteration stopped by an interrupt
  auto evaluate = [&](int iteration) {
    const double t0 = thread_cpu_seconds();
    IterationMetrics m;
    m.iteration = iteration;
    m.samples = algorithm->total_samples();
    const Critic* critic = algorithm->critic();
    m.theta_norm = critic ? critic->theta().norm() : kNaN;
    m.u_norm = algorithm->policy().parameters().norm();
    m.train_cpu_seconds = result.train_cpu_seconds;
    m.mean_steps = m.success_rate = m.mse_vstar = m.mse_vpi = kNaN;
    if (episodic && spec.evaluation.episodes > 0) {
      const EpisodeStats st = evaluator.evaluate(algorithm->policy(), spec.evaluation.episodes,
                                                 derive_seed(result.seed, kEvalStream, static_cast<uint64_t>(iteration)),
                                                 spec.evaluation.greedy);
      if (st.interrupted) {
        interrupted = true;
        return;
      }
      m.mean_steps = st.mean_steps;
      m.success_rate = st.success_rate;  // a faulted episode counts as a failure
      if (st.faults > 0 && !result.diverged) {  // the dynamics overflowed: the run is a fault
        NumericalFault f;
        f.kind = NumericalFault::Kind::kNonFinite;
        f.sample = st.first_fault_step;
        f.step = "environment state in an evaluation episode";
        f.value = std::numeric_limits<double>::quiet_NaN();
        result.diverged = true;
        result.fault = {f, iteration, "environment"};
        result.fault_text = result.fault.describe() + " (episode " + std::to_string(st.first_fault_episode) + "; " +
                            std::to_string(st.faults) + " of " + std::to_string(spec.evaluation.episodes) +
                            " evaluation episodes)";
      }
    }
    if (task.value_errors && critic) {
      ValueErrors e = task.value_errors(*train_env, *features, *critic, algorithm->policy(), spec.algorithm_params.gamma);
      m.mse_vstar = e.mse_vstar;
      m.mse_vpi = e.mse_vpi;
      m.left_probability = std::move(e.action0_probability);
    }
    result.iterations.push_back(std::move(m));
    result.eval_cpu_seconds += thread_cpu_seconds() - t0;
  };

  evaluate(0);
  if (!interrupted && on_iteration) on_iteration(result.iterations.back());
  Eigen::MatrixXd last_completed_policy = algorithm->policy().parameters();
  bool finished = !interrupted;
  const bool faulted_at_start = result.diverged;  // the start policy's evaluation faulted
  for (int it = 1; it <= spec.iterations && finished && !faulted_at_start; ++it) {
    if (keep_going && !keep_going()) {
      finished = false;
      break;
    }
    const double t0 = thread_cpu_seconds();
    const bool ok = algorithm->train_iteration(*train_env, *features, train_rng);
    result.train_cpu_seconds += thread_cpu_seconds() - t0;
    if (!ok && !algorithm->fault()) {  // stopped mid-iteration by an interrupt: abandon the run
      finished = false;
      break;
    }
    if (!ok) {
      result.diverged = true;
      result.fault = algorithm->fault();
      result.fault_text = algorithm->fault().describe();
      break;
    }
    last_completed_policy = algorithm->policy().parameters();
    evaluate(it);
    if (interrupted) {  // the evaluation was cut short: its metrics are not recorded
      finished = false;
      break;
    }
    if (on_iteration) on_iteration(result.iterations.back());
    if (result.diverged) break;  // an evaluation episode faulted
  }
  result.final_policy = std::move(last_completed_policy);  // a diverged iteration's U may be non-finite
  if (complete) *complete = finished;
  return result;
}

}  // namespace cipg
