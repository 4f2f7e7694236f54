// Environment step throughput for every registered (environment, backend) pair.
#include <benchmark/benchmark.h>

#include "envs/registry.h"

namespace cipg {
namespace {

// One control step with uniformly random actions; episodes that end are restarted outside the
// measured work only in the sense that reset is cheap compared with many steps.
void BM_Env_Step(benchmark::State& state, std::string id, std::string backend) {
  auto env = make_environment(id, backend);
  const EnvSpec& spec = env->spec();
  std::vector<double> obs(spec.observation.dim());
  env->reset(1, obs);
  Rng actions(2);
  for (auto _ : state) {
    const StepResult r = env->step(actions.uniform_int(spec.num_actions()), obs);
    benchmark::DoNotOptimize(obs.data());
    if (r.done()) env->reset(obs);
  }
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// i.i.d. training transition: sample a state, set it, step once (what every training sample costs).
void BM_Env_SampleSetStep(benchmark::State& state, std::string id, std::string backend) {
  auto env = make_environment(id, backend);
  const EnvSpec& spec = env->spec();
  std::vector<double> obs(spec.observation.dim()), s(spec.state.dim());
  Rng rng(3);
  for (auto _ : state) {
    env->sample_state(rng, s);
    env->set_state(s);
    benchmark::DoNotOptimize(env->step(rng.uniform_int(spec.num_actions()), obs));
  }
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

const bool registered = [] {
  for (const auto& e : environment_registry()) {
    benchmark::RegisterBenchmark(("BM_Env_Step/" + e.id + "/" + e.backend).c_str(), BM_Env_Step, e.id, e.backend);
    benchmark::RegisterBenchmark(("BM_Env_SampleSetStep/" + e.id + "/" + e.backend).c_str(), BM_Env_SampleSetStep,
                                 e.id, e.backend);
  }
  return true;
}();

}  // namespace
}  // namespace cipg
