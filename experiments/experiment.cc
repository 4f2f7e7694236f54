#include "experiments/experiment.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "algorithms/evaluation.h"
#include "core/error.h"
#include "core/hash.h"
#include "envs/registry.h"
#include "experiments/metrics.h"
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
  protocol.bind(p);
  algorithm_params.bind(p);
  features.bind(p);
  evaluation.bind(p);
}

std::string ExperimentSpec::name() const { return env + "-" + backend + "-" + algorithm; }

namespace {

template <class Entry>
const Entry& resolved(const Entry* entry, const char* what) {
  if (!entry) throw std::logic_error(std::string("ExperimentSpec: the ") + what + " was not resolved (use make_experiment)");
  return *entry;
}

}  // namespace

const Task& ExperimentSpec::task() const { return resolved(entries.task, "task"); }
const EnvironmentEntry& ExperimentSpec::environment() const { return resolved(entries.environment, "environment"); }
const AlgorithmEntry& ExperimentSpec::algorithm_entry() const { return resolved(entries.algorithm, "algorithm"); }

ExperimentEntries resolve_experiment(std::string_view env, std::string_view backend, std::string_view algorithm) {
  ExperimentEntries e;
  e.environment = &find_environment(env, backend);
  e.task = &find_task(env);
  e.algorithm = &find_algorithm(algorithm);
  return e;
}

ExperimentSpec default_experiment(const ExperimentEntries& entries) {
  ExperimentSpec spec;
  spec.entries = entries;
  const Task& task = spec.task();
  spec.env = spec.environment().id;
  spec.backend = spec.environment().backend;
  spec.iterations = task.protocol.iterations;
  spec.protocol = task.protocol_params();
  if (entries.algorithm) {  // (a results reader may not know the algorithm: load_experiment_protocol)
    spec.algorithm = spec.algorithm_entry().name;
    spec.algorithm_params = task.algorithm_options(spec.algorithm_entry());
  }
  spec.evaluation.episodes = task.protocol.eval_episodes;
  spec.evaluation.max_steps = task.protocol.eval_max_steps;
  spec.features = task.features;
  return spec;
}

ExperimentSpec make_experiment(const ExperimentEntries& entries, const ParamMap& env_params, const ParamMap& overrides) {
  ExperimentSpec spec = default_experiment(entries);
  spec.env_params = env_params;
  ParamList list;
  spec.bind(list);
  list.apply(overrides, "experiment " + spec.name());
  const Task& task = spec.task();
  if (task.check_params) {
    const std::string error = task.check_params(spec.protocol);
    require_input(error.empty(), "experiment " + spec.name() + ": " + error);
  }
  // validate the environment, evaluation and feature parameters now, not in a worker thread
  const auto train_env = make_training_environment(spec);
  for (const std::string& metric : task.metrics) {  // a task names known metrics only
    std::vector<std::string> known;
    for (const MetricInfo& m : metric_catalogue()) known.push_back(m.name);
    require_input(std::find(known.begin(), known.end(), metric) != known.end(),
                  "task " + task.id + " reports the unknown metric '" + metric + "'; known metrics: " + join_names(known));
  }
  require_input(!task.reports("success_rate") || train_env->spec().goal != EnvSpec::Goal::kNone,
                "task " + task.id + " reports success_rate, but its environment has no goal (EnvSpec::goal); report "
                "mean_return or mean_steps instead");
  make_evaluation_environment(spec);
  make_feature_map(spec.features, train_env->spec());
  return spec;
}

ExperimentSpec make_experiment(const std::string& env, const std::string& backend, const std::string& algorithm,
                               const ParamMap& env_params, const ParamMap& overrides) {
  return make_experiment(resolve_experiment(env, backend, algorithm), env_params, overrides);
}

ParamMap evaluation_env_params(const ExperimentSpec& spec) {
  ParamMap params = spec.env_params;
  if (spec.evaluation.max_steps > 0) params["max_episode_steps"] = std::to_string(spec.evaluation.max_steps);
  return params;
}

std::unique_ptr<Environment> make_training_environment(const ExperimentSpec& spec) {
  return spec.environment().make(spec.env_params);
}

std::unique_ptr<Environment> make_evaluation_environment(const ExperimentSpec& spec) {
  return spec.environment().make(evaluation_env_params(spec));
}

unsigned long long run_seed(const ExperimentSpec& spec, int run) {
  return derive_seed(spec.seed, fnv1a(spec.env), static_cast<uint64_t>(run));
}

RunResult run_experiment(const ExperimentSpec& spec, int run, const std::function<bool()>& keep_going, bool* complete,
                         const IterationObserver& on_iteration, int evaluation_threads) {
  RunResult result;
  result.run = run;
  result.seed = run_seed(spec, run);
  auto train_env = make_training_environment(spec);
  const auto eval_env = make_evaluation_environment(spec);
  const std::shared_ptr<const FeatureMap> features = make_feature_map(spec.features, train_env->spec());
  const Task& task = spec.task();
  AlgorithmSetup setup;
  setup.protocol = spec.protocol;
  setup.options = spec.algorithm_params;
  setup.shape = algorithm_shape(train_env->spec(), *features);
  setup.features = features;
  setup.env = &train_env->spec();
  const auto algorithm = spec.algorithm_entry().make(setup);
  Rng train_rng = training_streams(result.seed, *train_env);
  const bool episodic = reports_episodes(task);  // the task says which metrics it reports
  EvaluationOptions eval_options;
  eval_options.batched = spec.evaluation.batched;
  eval_options.threads = std::max(1, evaluation_threads);
  eval_options.make_environment = [&spec] { return make_evaluation_environment(spec); };
  PolicyEvaluator evaluator(*eval_env, eval_options);

  bool interrupted = false;  // an evaluation or training iteration stopped by an interrupt
  auto evaluate = [&](int iteration) {
    const double t0 = thread_cpu_seconds();
    IterationMetrics m;
    m.iteration = iteration;
    m.samples = algorithm->total_samples();
    const Critic* critic = algorithm->critic();
    m.theta_norm = critic ? critic->theta().norm() : kNaN;
    m.u_norm = algorithm->policy().parameter_norm();
    m.train_cpu_seconds = result.train_cpu_seconds;
    m.mean_steps = m.success_rate = m.mean_return = m.mse_vstar = m.mse_vpi = kNaN;
    if (episodic && spec.evaluation.episodes > 0) {
      const EpisodeStats st = evaluator.evaluate(algorithm->policy(), spec.evaluation.episodes,
                                                 derive_seed(result.seed, kEvalStream, static_cast<uint64_t>(iteration)),
                                                 spec.evaluation.greedy);
      if (st.interrupted) {
        interrupted = true;
        return;
      }
      if (task.reports("mean_steps")) m.mean_steps = st.mean_steps;
      if (task.reports("success_rate")) m.success_rate = st.success_rate;  // a faulted episode counts as a failure
      if (task.reports("mean_return")) m.mean_return = st.mean_return;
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
      ValueErrors e = task.value_errors(*train_env, *features, *critic, algorithm->policy(), spec.protocol.gamma);
      m.mse_vstar = e.mse_vstar;
      m.mse_vpi = e.mse_vpi;
      m.left_probability = std::move(e.action0_probability);
    }
    result.iterations.push_back(std::move(m));
    result.eval_cpu_seconds += thread_cpu_seconds() - t0;
  };

  evaluate(0);
  if (!interrupted && on_iteration) on_iteration(result.iterations.back());
  PolicyData last_completed_policy = algorithm->policy().data();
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
    last_completed_policy = algorithm->policy().data();
    evaluate(it);
    if (interrupted) {  // the evaluation was cut short: its metrics are not recorded
      finished = false;
      break;
    }
    if (on_iteration) on_iteration(result.iterations.back());
    if (result.diverged) break;  // an evaluation episode faulted
  }
  result.final_policy = std::move(last_completed_policy);  // a diverged iteration's parameters may be non-finite
  if (complete) *complete = finished;
  return result;
}

}  // namespace cipg
