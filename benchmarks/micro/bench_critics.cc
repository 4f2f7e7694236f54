// Per-sample update cost of each critic over the feature dimension n, and the actor's policy work.
#include <benchmark/benchmark.h>

#include "algorithms/critic.h"
#include "algorithms/features.h"
#include "algorithms/policy.h"
#include "envs/registry.h"
#include "tasks/task.h"

namespace cipg {
namespace {

// A fixed pool of random transitions cycled through, so the timed loop only updates.
struct Stream {
  explicit Stream(int n, int size = 256) : phi(n, size), next(n, size), reward(size) {
    Rng rng(1);
    for (int j = 0; j < size; ++j) {
      for (int i = 0; i < n; ++i) {
        phi(i, j) = rng.uniform(0, 1);
        next(i, j) = rng.uniform(0, 1);
      }
      reward(j) = rng.uniform(-1, 1);
    }
  }
  Eigen::MatrixXd phi, next;
  Eigen::VectorXd reward;
};

void BM_Critic_Update(benchmark::State& state, CriticKind kind) {
  const int n = static_cast<int>(state.range(0));
  CriticParams p;
  p.xi = 1e-2;
  auto critic = make_critic(kind, n, p);
  const Stream s(n);
  const auto size = s.phi.cols();
  Eigen::Index j = 0;
  for (auto _ : state) {
    if (!critic->update(s.phi.col(j), s.reward(j), 0.9, s.next.col(j))) {
      state.SkipWithError(critic->fault().describe().c_str());
      break;
    }
    if (++j == size) j = 0;
    if (critic->samples() >= 100000) {
      state.PauseTiming();
      critic->reset();  // keep the matrices in their typical range
      state.ResumeTiming();
    }
  }
  state.counters["updates/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["n"] = n;
}

void CriticSizes(benchmark::internal::Benchmark* b) {
  for (int n : {5, 10, 12, 20, 40, 80}) b->Arg(n);
}

BENCHMARK_CAPTURE(BM_Critic_Update, rlstd, CriticKind::kRlstd)->Apply(CriticSizes);
BENCHMARK_CAPTURE(BM_Critic_Update, rc, CriticKind::kRc)->Apply(CriticSizes);
BENCHMARK_CAPTURE(BM_Critic_Update, rrc, CriticKind::kRrc)->Apply(CriticSizes);
BENCHMARK_CAPTURE(BM_Critic_Update, frrc, CriticKind::kFrrc)->Apply(CriticSizes);
BENCHMARK_CAPTURE(BM_Critic_Update, td0, CriticKind::kTd0)->Apply(CriticSizes);

void BM_Features(benchmark::State& state, std::string env_id) {
  auto env = make_environment(env_id);
  auto features = make_task_features(env->spec());
  std::vector<double> s(env->spec().state.dim()), obs(env->spec().observation.dim());
  Rng rng(2);
  env->sample_state(rng, s);
  env->set_state(s);
  env->observe(obs);
  Eigen::VectorXd phi(features->dim());
  for (auto _ : state) {
    features->compute(obs, phi);
    benchmark::DoNotOptimize(phi.data());
    obs[0] += 1e-9;
  }
  state.counters["maps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Features, chain, std::string("chain"));
BENCHMARK_CAPTURE(BM_Features, pendulum, std::string("pendulum"));
BENCHMARK_CAPTURE(BM_Features, mountain_car, std::string("mountain_car"));

void BM_Policy_ProbabilitiesAndSample(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), m = 3;
  GibbsPolicy pi(n, m);
  Rng rng(3);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < m; ++a) pi.parameters()(i, a) = rng.uniform(-1, 1);
  Eigen::VectorXd phi = Eigen::VectorXd::Constant(n, 0.3), probs(m);
  for (auto _ : state) {
    pi.probabilities(phi, probs);
    benchmark::DoNotOptimize(GibbsPolicy::sample(probs, rng));
  }
  state.counters["draws/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Policy_ProbabilitiesAndSample)->Arg(10)->Arg(13);

void BM_Policy_Ascend(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), m = 3;
  GibbsPolicy pi(n, m);
  Eigen::VectorXd phi = Eigen::VectorXd::Constant(n, 0.3), probs = Eigen::VectorXd::Constant(m, 1.0 / m);
  for (auto _ : state) {
    pi.ascend(phi, 1, probs, 1e-3);
    benchmark::DoNotOptimize(pi.parameters().data());
  }
  state.counters["updates/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Policy_Ascend)->Arg(10)->Arg(13);

}  // namespace
}  // namespace cipg
