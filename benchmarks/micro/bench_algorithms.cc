// Evaluation rollouts (environment step + features + Gibbs policy) and whole training iterations.
#include <benchmark/benchmark.h>

#include "algorithms/evaluation.h"
#include "envs/registry.h"
#include "tasks/task.h"

namespace cipg {
namespace {

// One evaluation step: phi(s), pi(.|s), sample a, step; episodes restart when they end.
void BM_EvalRollout(benchmark::State& state, std::string id, std::string backend) {
  auto env = make_environment(id, backend);
  auto features = make_task_features(env->spec());
  GibbsPolicy pi(features->dim(), env->spec().num_actions());
  Rng rng(4);
  for (int i = 0; i < pi.feature_dim(); ++i)
    for (int a = 0; a < pi.num_actions(); ++a) pi.parameters()(i, a) = rng.uniform(-1, 1);
  std::vector<double> obs(env->spec().observation.dim());
  Eigen::VectorXd phi(features->dim()), probs(env->spec().num_actions());
  env->reset(1, obs);
  for (auto _ : state) {
    features->compute(obs, phi);
    pi.probabilities(phi, probs);
    const StepResult r = env->step(GibbsPolicy::sample(probs, rng), obs);
    if (r.done()) env->reset(obs);
  }
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// One training iteration of the paper (m i.i.d. samples: sample, set, act, step, critic, actor).
void BM_TrainingIteration(benchmark::State& state, std::string id, std::string backend, std::string algorithm) {
  auto env = make_environment(id, backend);
  const std::shared_ptr<const FeatureMap> features = make_task_features(env->spec());
  const AlgorithmEntry& entry = find_algorithm(algorithm);
  const auto learner = entry.make(task_algorithm_setup(entry, find_task(id), env->spec(), features));
  Rng rng = training_streams(1, *env);
  for (auto _ : state) {
    if (!learner->train_iteration(*env, *features, rng)) {
      state.SkipWithError(learner->fault().describe().c_str());
      break;
    }
  }
  state.counters["samples/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * find_task(id).protocol.samples_per_iteration, benchmark::Counter::kIsRate);
}

const bool registered = [] {
  for (const auto& e : environment_registry()) {
    benchmark::RegisterBenchmark(("BM_EvalRollout/" + e.id + "/" + e.backend).c_str(), BM_EvalRollout, e.id, e.backend);
    for (const auto& a : algorithm_registry())
      benchmark::RegisterBenchmark(("BM_TrainingIteration/" + e.id + "/" + e.backend + "/" + a.name).c_str(),
                                   BM_TrainingIteration, e.id, e.backend, a.name)
          ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
}  // namespace cipg
