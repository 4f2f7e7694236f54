// Environment step throughput for every registered (environment, backend) pair.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "envs/batch_env.h"
#include "envs/registry.h"

namespace cipg {
namespace {

// One control step with uniformly random actions; episodes that end are restarted outside the
// measured work only in the sense that reset is cheap compared with many steps.
void BM_Env_Step(benchmark::State& state, std::string id, std::string backend, ParamMap params) {
  auto env = make_environment(id, backend, params);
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
void BM_Env_SampleSetStep(benchmark::State& state, std::string id, std::string backend, ParamMap params) {
  auto env = make_environment(id, backend, params);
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

// Bytes in use on the heap (glibc's mallinfo2: small blocks plus mmapped ones).
double heap_bytes() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd);
}

// Resident set size of the process in bytes (/proc/self/status, VmRSS).
double rss_bytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  double kib = 0;
  while (status >> key) {
    if (key == "VmRSS:") {
      status >> kib;
      break;
    }
    status.ignore(4096, '\n');
  }
  return kib * 1024.0;
}

// Memory per environment instance: build 1000 instances, reset each and take 10 steps (so lazily
// built engine state such as contacts and solver caches exists), and divide the growth of the heap
// and of the resident set by 1000. Runs once; the figures are counters, not times.
void BM_Env_Memory(benchmark::State& state, std::string id, std::string backend, ParamMap params) {
  constexpr int kInstances = 1000;
  for (auto _ : state) {
    std::vector<std::unique_ptr<Environment>> envs;
    envs.reserve(kInstances);
    std::vector<double> obs(16);
    const double heap0 = heap_bytes(), rss0 = rss_bytes();
    for (int i = 0; i < kInstances; ++i) {
      envs.push_back(make_environment(id, backend, params));
      const int d = envs.back()->spec().observation.dim();
      std::span<double> o(obs.data(), static_cast<size_t>(d));
      envs.back()->reset(static_cast<uint64_t>(i), o);
      for (int t = 0; t < 10; ++t) envs.back()->step(t % envs.back()->spec().num_actions(), o);
    }
    state.counters["heap_B_per_env"] = (heap_bytes() - heap0) / kInstances;
    state.counters["rss_B_per_env"] = (rss_bytes() - rss0) / kInstances;
    benchmark::DoNotOptimize(envs.data());
  }
}

// Memory per lane of a batch of 4096 lanes (envs/batch_env.h: the pair's registered batch, the Box2D
// car's shared worlds, or one scalar environment per lane): built, every lane reset and 10 steps
// taken, as BM_Env_Memory does per instance. Runs once; the figures are counters.
void BM_Batch_Memory(benchmark::State& state, std::string id, std::string backend) {
  constexpr int kLanes = 4096;
  for (auto _ : state) {
    const double heap0 = heap_bytes(), rss0 = rss_bytes();
    auto batch = make_batch_environment(id, backend, {}, kLanes);
    for (int i = 0; i < kLanes; ++i) batch->reset_lane(i, static_cast<uint64_t>(i));
    std::vector<int> actions(kLanes);
    for (int t = 0; t < 10; ++t) {
      for (int i = 0; i < kLanes; ++i) actions[static_cast<size_t>(i)] = (t + i) % batch->spec().num_actions();
      batch->step(kLanes, actions);
    }
    state.counters["heap_B_per_lane"] = (heap_bytes() - heap0) / kLanes;
    state.counters["rss_B_per_lane"] = (rss_bytes() - rss0) / kLanes;
    state.counters["rss_MB_4096_lanes"] = (rss_bytes() - rss0) / 1e6;
    benchmark::DoNotOptimize(batch.get());
  }
}

// Registers the three benchmarks of one configuration under "<id>/<label>".
void register_configuration(const std::string& id, const std::string& backend, const std::string& label,
                            const ParamMap& params) {
  const std::string key = id + "/" + label;
  benchmark::RegisterBenchmark(("BM_Env_Step/" + key).c_str(), BM_Env_Step, id, backend, params);
  benchmark::RegisterBenchmark(("BM_Env_SampleSetStep/" + key).c_str(), BM_Env_SampleSetStep, id, backend, params);
  benchmark::RegisterBenchmark(("BM_Env_Memory/" + key).c_str(), BM_Env_Memory, id, backend, params)
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
}

const bool registered = [] {
  for (const auto& e : environment_registry()) {
    register_configuration(e.id, e.backend, e.backend, {});
    // A/B in one run: the Box2D car's model before the tangent hill (800-edge chain, 4 substeps)
    if (e.id == "mountain_car" && e.backend == "box2d")
      register_configuration(e.id, e.backend, "box2d_chain", {{"hill_shape", "chain"}, {"substeps", "4"}});
  }
  for (const char* backend : {"box2d", "analytic"})
    benchmark::RegisterBenchmark((std::string("BM_Batch_Memory/mountain_car/") + backend).c_str(), BM_Batch_Memory,
                                 "mountain_car", backend)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
}  // namespace cipg
