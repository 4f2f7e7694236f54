// Batched vs scalar, in one binary invocation: the SIMD step of the analytic car, pendulum and
// cart-pole at B = 1, 8, 64, 1024 lanes beside the scalar step; the evaluation rollout (step +
// features + policy + sampling) batched beside scalar; and a whole evaluation (100 episodes of the
// task protocol) on both paths of evaluate_policy.
#include <benchmark/benchmark.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/evaluation.h"
#include "algorithms/gibbs_kind.h"
#include "envs/batch_env.h"
#include "envs/registry.h"
#include "envs/vector_env.h"
#include "tasks/task.h"

namespace cipg {
namespace {

// A fixed random policy (U entries uniform in [-2, 2]): episodes of a few to a few hundred steps.
GibbsPolicy random_policy(int n, int m) {
  GibbsPolicy pi(n, m);
  Rng rng(17);
  for (int k = 0; k < n; ++k)
    for (int a = 0; a < m; ++a) pi.parameters()(k, a) = rng.uniform(-2, 2);
  return pi;
}

// Restarts every lane of [0, count) whose episode ended (part of the measured work, as in evaluation).
void restart_ended(BatchEnvironment& batch, int count, uint64_t& seed) {
  for (int i = 0; i < count; ++i)
    if (batch.terminated(i) || batch.truncated(i)) batch.reset_lane(i, seed++);
}

// One SIMD step of B lanes under random actions; steps/s counts lane steps.
void BM_Batch_Step(benchmark::State& state, std::string id) {
  const int lanes = static_cast<int>(state.range(0));
  auto batch = make_batch_environment(id, "analytic", {}, lanes);
  uint64_t seed = 1;
  for (int i = 0; i < lanes; ++i) batch->reset_lane(i, seed++);
  Rng rng(2);
  std::vector<int> actions(static_cast<size_t>(lanes));
  for (int& a : actions) a = rng.uniform_int(batch->spec().num_actions());
  for (auto _ : state) {
    batch->step(lanes, actions);
    benchmark::DoNotOptimize(batch->observation(0));
    restart_ended(*batch, lanes, seed);
  }
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * lanes, benchmark::Counter::kIsRate);
}

// One step of the batch engine's vector environment (envs/vector_env.h: the batch plus Gymnasium's
// next-step autoreset, the work under cipg.VectorEnv) over N environments under fixed random actions;
// steps/s counts environment steps. Arg 1 is the thread count.
void BM_Vector_Step(benchmark::State& state, std::string id, std::string backend) {
  const int n = static_cast<int>(state.range(0));
  VectorOptions options;
  options.threads = static_cast<int>(state.range(1));
  auto v = make_vector_environment(id, backend, {}, n, options);
  std::vector<std::optional<uint64_t>> seeds;
  for (int i = 0; i < n; ++i) seeds.emplace_back(i);
  v->reset(seeds);
  Rng rng(2);
  std::vector<int64_t> actions(static_cast<size_t>(n));
  for (auto& a : actions) a = rng.uniform_int(v->spec().num_actions());
  for (auto _ : state) {
    v->step(actions);
    benchmark::DoNotOptimize(v->observations());
  }
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * n, benchmark::Counter::kIsRate);
}

// The scalar step of the same model (BM_Env_Step's loop), for the ratio in the same run.
void BM_Batch_ScalarStep(benchmark::State& state, std::string id) {
  auto env = make_environment(id, "analytic");
  std::vector<double> obs(static_cast<size_t>(env->spec().observation.dim()));
  env->reset(1, obs);
  Rng rng(2);
  const int action = rng.uniform_int(env->spec().num_actions());
  for (auto _ : state) {
    const StepResult r = env->step(action, obs);
    benchmark::DoNotOptimize(obs.data());
    if (r.done()) env->reset(obs);
  }
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Step + task features + Gibbs probabilities + sampling for B lanes (the batched evaluation loop).
void BM_Batch_EvalRollout(benchmark::State& state, std::string id) {
  const int lanes = static_cast<int>(state.range(0));
  auto batch = make_batch_environment(id, "analytic", {}, lanes);
  auto features = make_task_features(batch->spec());
  const int m = batch->spec().num_actions(), stride = batch->stride();
  const GibbsPolicy pi = random_policy(features->dim(), m);
  std::vector<double> phi(static_cast<size_t>(features->dim() * stride)), probs(static_cast<size_t>(m * stride)),
      work(features->batch_workspace(stride));
  std::vector<const double*> obs;
  for (int c = 0; c < batch->spec().observation.dim(); ++c) obs.push_back(batch->observation(c));
  std::vector<int> actions(static_cast<size_t>(lanes));
  std::vector<Rng> action_rngs;
  uint64_t seed = 1;
  for (int i = 0; i < lanes; ++i) {
    batch->reset_lane(i, seed++);
    action_rngs.emplace_back(seed++);
  }
  for (auto _ : state) {
    features->compute_batch(obs, lanes, stride, phi.data(), work.data());
    pi.probabilities_batch(phi.data(), stride, lanes, probs.data());
    for (int i = 0; i < lanes; ++i)
      actions[static_cast<size_t>(i)] = GibbsPolicy::sample_lane(probs.data(), stride, m, i, action_rngs[static_cast<size_t>(i)]);
    batch->step(lanes, actions);
    restart_ended(*batch, lanes, seed);
  }
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * lanes, benchmark::Counter::kIsRate);
}

// The same work one environment at a time (the scalar evaluation loop).
void BM_Batch_ScalarEvalRollout(benchmark::State& state, std::string id) {
  auto env = make_environment(id, "analytic");
  auto features = make_task_features(env->spec());
  const int m = env->spec().num_actions();
  const GibbsPolicy pi = random_policy(features->dim(), m);
  std::vector<double> obs(static_cast<size_t>(env->spec().observation.dim()));
  Eigen::VectorXd phi(features->dim()), probs(m);
  Rng action_rng(3);
  env->reset(1, obs);
  for (auto _ : state) {
    features->compute(obs, phi);
    pi.probabilities(phi, probs);
    const StepResult r = env->step(GibbsPolicy::sample(probs, action_rng), obs);
    if (r.done()) env->reset(obs);
  }
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// A whole evaluation of the task protocol's 100 episodes, batched (arg 1) or one at a time (arg 0).
void BM_Batch_Evaluate(benchmark::State& state, std::string id) {
  auto env = make_environment(id, "analytic");
  const std::shared_ptr<const FeatureMap> features = make_task_features(env->spec());
  const FeatureGibbsPolicy pi(features, random_policy(features->dim(), env->spec().num_actions()).parameters());
  EvaluationOptions options;
  options.batched = state.range(0) != 0;
  PolicyEvaluator evaluator(*env, options);
  double steps = 0;
  uint64_t seed = 1;
  for (auto _ : state) {
    const EpisodeStats st = evaluator.evaluate(pi, 100, seed++, false);
    steps += st.mean_steps * st.episodes;
  }
  state.counters["steps/s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
}

void register_all() {
  for (const char* id : {"mountain_car", "pendulum", "cartpole"}) {
    benchmark::RegisterBenchmark((std::string("BM_Batch_Step/") + id).c_str(), BM_Batch_Step, id)
        ->Arg(1)->Arg(8)->Arg(64)->Arg(1024)->Arg(4096);
    benchmark::RegisterBenchmark((std::string("BM_Batch_ScalarStep/") + id).c_str(), BM_Batch_ScalarStep, id);
    benchmark::RegisterBenchmark((std::string("BM_Batch_EvalRollout/") + id).c_str(), BM_Batch_EvalRollout, id)
        ->Arg(1)->Arg(8)->Arg(64)->Arg(1024);
    benchmark::RegisterBenchmark((std::string("BM_Batch_ScalarEvalRollout/") + id).c_str(), BM_Batch_ScalarEvalRollout,
                                 id);
    benchmark::RegisterBenchmark((std::string("BM_Batch_Evaluate/") + id).c_str(), BM_Batch_Evaluate, id)
        ->Arg(0)->Arg(1);
  }
}

void register_vector() {
  for (const char* id : {"mountain_car", "pendulum", "cartpole"})
    benchmark::RegisterBenchmark((std::string("BM_Vector_Step/") + id + "/analytic").c_str(), BM_Vector_Step, id,
                                 "analytic")
        ->Args({1, 1})->Args({64, 1})->Args({1024, 1})->Args({4096, 1});
  benchmark::RegisterBenchmark("BM_Vector_Step/mountain_car/box2d", BM_Vector_Step, "mountain_car", "box2d")
      ->Args({64, 1})->Args({1024, 1})->Args({1024, 2})->Unit(benchmark::kMicrosecond);
}

const bool registered = (register_all(), register_vector(), true);

}  // namespace
}  // namespace cipg
