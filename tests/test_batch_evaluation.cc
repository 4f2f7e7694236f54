// The evaluation engine: the batched path against the one-at-a-time path (same per-episode streams,
// outcomes equal within their statistical intervals over 10^4 episodes), results independent of the
// batch size and of the number of threads, batched features and policy against their scalar forms,
// and the interrupt.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "algorithms/evaluation.h"
#include "algorithms/gibbs_kind.h"
#include "tests/alloc_counter.h"
#include "core/interrupt.h"
#include "envs/registry.h"
#include "tasks/task.h"

namespace cipg {
namespace {

// A stochastic policy on the task features whose logits favour the last action over the first by
// gain_c times the scaled observation component c (e.g. thrust along the velocity for the car): a
// policy that succeeds in a fair fraction of episodes, so success rates are informative.
GibbsPolicy leaning_policy(const FeatureMap& features, int num_actions, std::vector<std::pair<int, double>> gains) {
  GibbsPolicy pi(features.dim(), num_actions);
  const auto* rbf = dynamic_cast<const RbfFeatures*>(&features);
  EXPECT_NE(rbf, nullptr);
  const Eigen::MatrixXd c = rbf->centers();
  const int offset = features.dim() - static_cast<int>(c.rows());  // the constant feature
  for (int k = 0; k < c.rows(); ++k)
    for (const auto& [component, gain] : gains) {
      pi.parameters()(k + offset, 0) -= gain * c(k, component);
      pi.parameters()(k + offset, num_actions - 1) += gain * c(k, component);
    }
  return pi;
}

bool same_bits(const EpisodeStats& a, const EpisodeStats& b) {
  return a.episodes == b.episodes && a.mean_steps == b.mean_steps && a.success_rate == b.success_rate &&
         a.mean_return == b.mean_return && a.interrupted == b.interrupted;
}

TEST(BatchFeatures, BlockMatchesTheScalarFeaturesToAnUlp) {
  for (const char* id : {"mountain_car", "pendulum", "cartpole", "acrobot"}) {
    auto env = make_environment(id, "analytic");
    auto features = make_task_features(env->spec());
    const int n = features->dim(), d = env->spec().observation.dim(), count = 37, stride = 48;
    std::vector<double> obs_block(static_cast<size_t>(d * stride)), phi(static_cast<size_t>(n * stride)),
        work(features->batch_workspace(stride)), obs(static_cast<size_t>(d));
    std::vector<const double*> rows;
    for (int c = 0; c < d; ++c) rows.push_back(&obs_block[static_cast<size_t>(c * stride)]);
    Rng rng(4);
    std::vector<double> state(static_cast<size_t>(env->spec().state.dim()));
    for (int i = 0; i < count; ++i) {
      env->sample_state(rng, state);
      env->set_state(state);
      env->observe(obs);
      for (int c = 0; c < d; ++c) obs_block[static_cast<size_t>(c * stride + i)] = obs[static_cast<size_t>(c)];
    }
    features->compute_batch(rows, count, stride, phi.data(), work.data());
    Eigen::VectorXd one(n);
    double worst = 0;
    for (int i = 0; i < count; ++i) {
      for (int c = 0; c < d; ++c) obs[static_cast<size_t>(c)] = obs_block[static_cast<size_t>(c * stride + i)];
      features->compute(obs, one);
      for (int k = 0; k < n; ++k) {
        const double x = phi[static_cast<size_t>(k * stride + i)];
        worst = std::max(worst, std::fabs(x - one(k)) / std::max(std::fabs(one(k)), 1e-300));
      }
    }
    // one exp per axis factor (Highway's, at most 1 ulp from libm's) and up to d - 1 products
    EXPECT_LE(worst, 8 * 1.1e-16) << id;
  }
}

TEST(BatchPolicy, ProbabilitiesAndGreedyActionsMatchTheScalarPolicy) {
  auto env = make_environment("pendulum", "analytic");
  auto features = make_task_features(env->spec());
  GibbsPolicy pi(features->dim(), 3);
  Rng rng(9);
  for (int k = 0; k < features->dim(); ++k)
    for (int a = 0; a < 3; ++a) pi.parameters()(k, a) = rng.uniform(-3, 3);
  const int count = 20, stride = 32, n = features->dim();
  std::vector<double> phi(static_cast<size_t>(n * stride)), probs(static_cast<size_t>(3 * stride)),
      scratch(static_cast<size_t>(3 * stride));
  for (double& x : phi) x = rng.uniform();
  std::vector<int> greedy(static_cast<size_t>(count));
  pi.probabilities_batch(phi.data(), stride, count, probs.data());
  pi.greedy_batch(phi.data(), stride, count, greedy.data(), scratch.data());
  Eigen::VectorXd one(n), p(3);
  for (int i = 0; i < count; ++i) {
    for (int k = 0; k < n; ++k) one(k) = phi[static_cast<size_t>(k * stride + i)];
    pi.probabilities(one, p);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(probs[static_cast<size_t>(a * stride + i)], p(a), 1e-14);
    EXPECT_EQ(greedy[static_cast<size_t>(i)], pi.greedy(one));
    Rng r1(static_cast<uint64_t>(i)), r2(static_cast<uint64_t>(i));
    EXPECT_EQ(GibbsPolicy::sample_lane(probs.data(), stride, 3, i, r1), GibbsPolicy::sample(p, r2));
  }
}

// 10^4 episodes each way: the success rates and mean lengths agree within their intervals. The
// streams are the same, so most episodes are identical; a rounding difference that flips one
// sampled action or the failure test makes an episode diverge.
TEST(BatchEvaluation, OutcomesMatchTheScalarPathOver10000Episodes) {
  const struct {
    const char* id;
    ParamMap params;
    std::vector<std::pair<int, double>> gains;
  } cases[] = {{"mountain_car", {{"max_episode_steps", "140"}}, {{1, 4}}},
               {"pendulum", {{"max_episode_steps", "100"}}, {{0, 6}, {1, 6}}},
               {"cartpole", {{"max_episode_steps", "200"}}, {{2, 6}, {3, 1.5}}}};
  for (const auto& c : cases) {
    auto env = make_environment(c.id, "analytic", c.params);
    auto features = make_task_features(env->spec());
    const GibbsPolicy pi = leaning_policy(*features, env->spec().num_actions(), c.gains);
    const int episodes = 10000;
    EvaluationOptions scalar_options;
    scalar_options.batched = false;
    const EpisodeStats s = evaluate_policy(*env, *features, pi, episodes, 77, false, scalar_options);
    const EpisodeStats b = evaluate_policy(*env, *features, pi, episodes, 77, false);
    std::printf("%-12s success %.4f vs %.4f, mean steps %.3f vs %.3f (scalar vs batched)\n", c.id, s.success_rate,
                b.success_rate, s.mean_steps, b.mean_steps);
    EXPECT_GT(s.success_rate, 0.05) << c.id << ": the test policy should succeed sometimes";
    EXPECT_LT(s.success_rate, 0.95) << c.id << ": and fail sometimes";
    // 4-sigma intervals of a proportion and of a mean (episode lengths are at most the limit)
    const double rate_sigma = std::sqrt(s.success_rate * (1 - s.success_rate) / episodes);
    EXPECT_NEAR(b.success_rate, s.success_rate, 4 * rate_sigma) << c.id;
    const double limit = std::stod(c.params.begin()->second);
    EXPECT_NEAR(b.mean_steps, s.mean_steps, 4 * (limit / 2) / std::sqrt(episodes)) << c.id;
  }
}

TEST(BatchEvaluation, ResultsDoNotDependOnTheBatchSize) {
  for (const char* id : {"mountain_car", "pendulum", "cartpole"}) {
    auto env = make_environment(id, "analytic", {{"max_episode_steps", "300"}});
    auto features = make_task_features(env->spec());
    const GibbsPolicy pi = leaning_policy(*features, env->spec().num_actions(), {{1, 3}});
    EvaluationOptions options;
    options.batch_size = 1024;
    const EpisodeStats reference = evaluate_policy(*env, *features, pi, 100, 5, false, options);
    const EpisodeStats greedy_reference = evaluate_policy(*env, *features, pi, 100, 5, true, options);
    for (int size : {1, 7, 64}) {
      options.batch_size = size;
      EXPECT_TRUE(same_bits(evaluate_policy(*env, *features, pi, 100, 5, false, options), reference)) << id << size;
      EXPECT_TRUE(same_bits(evaluate_policy(*env, *features, pi, 100, 5, true, options), greedy_reference))
          << id << size;
    }
  }
}

TEST(BatchEvaluation, PhysicsEpisodesInParallelDoNotDependOnTheThreadCount) {
  for (const auto& [id, backend] : {std::pair{"mountain_car", "box2d"}, std::pair{"pendulum", "bullet"}}) {
    const ParamMap params{{"max_episode_steps", "40"}};
    auto env = make_environment(id, backend, params);
    const std::shared_ptr<const FeatureMap> features = make_task_features(env->spec());
    const GibbsPolicy pi = leaning_policy(*features, env->spec().num_actions(), {{1, 3}});
    const FeatureGibbsPolicy kind(features, pi.parameters());
    EvaluationOptions options;
    options.make_environment = [&] { return make_environment(id, backend, params); };
    const EpisodeStats one = evaluate_policy(*env, *features, pi, 7, 13, false, options);
    EXPECT_EQ(one.episodes, 7);
    EXPECT_GT(one.mean_steps, 0);
    for (int threads : {2, 3}) {
      options.threads = threads;
      PolicyEvaluator evaluator(*env, options);
      EXPECT_TRUE(same_bits(evaluator.evaluate(kind, 7, 13, false), one)) << id << " " << threads;
      EXPECT_TRUE(same_bits(evaluator.evaluate(kind, 7, 13, false), one)) << id << " reused " << threads;
    }
  }
}

TEST(BatchEvaluation, TheOneAtATimePathRunsEpisodeZeroOnTheFormerStreams) {
  // episode 0 draws from derive_seed(seed, 2, 0) and derive_seed(seed, 1, 0): a hand-written loop
  // over one episode on those streams gives the same length
  auto env = make_environment("mountain_car", "analytic", {{"max_episode_steps", "500"}});
  auto features = make_task_features(env->spec());
  const GibbsPolicy pi = leaning_policy(*features, 3, {{1, 4}});
  std::vector<double> obs(2);
  Eigen::VectorXd phi(features->dim()), probs(3);
  env->reset(derive_seed(21, 2, 0), obs);
  Rng action_rng(derive_seed(21, 1, 0));
  int steps = 0;
  StepResult r;
  do {
    features->compute(obs, phi);
    pi.probabilities(phi, probs);
    r = env->step(GibbsPolicy::sample(probs, action_rng), obs);
    ++steps;
  } while (!r.done());
  EvaluationOptions options;
  options.batched = false;
  EXPECT_EQ(evaluate_policy(*env, *features, pi, 1, 21, false, options).mean_steps, steps);
}

TEST(BatchEvaluation, ARepeatedBatchedEvaluationAllocatesNothing) {
  if (!testing::allocation_counting_available()) GTEST_SKIP() << "allocation counting needs the plain allocator";
  for (const char* id : {"mountain_car", "pendulum", "cartpole"}) {
    auto env = make_environment(id, "analytic", {{"max_episode_steps", "300"}});
    const std::shared_ptr<const FeatureMap> features = make_task_features(env->spec());
    const FeatureGibbsPolicy pi(features, leaning_policy(*features, env->spec().num_actions(), {{1, 3}}).parameters());
    PolicyEvaluator evaluator(*env);
    evaluator.evaluate(pi, 100, 1, false);  // builds the batch and its blocks
    const long before = testing::allocation_count();
    evaluator.evaluate(pi, 100, 2, false);
    evaluator.evaluate(pi, 100, 3, true);
    EXPECT_EQ(testing::allocation_count() - before, 0) << id;
  }
}

TEST(BatchEvaluation, AnInterruptStopsBothPaths) {
  auto env = make_environment("mountain_car", "analytic");
  auto features = make_task_features(env->spec());
  const GibbsPolicy reverse = leaning_policy(*features, 3, {{1, -50}});  // never reaches the goal
  request_interrupt();
  for (bool batched : {true, false}) {
    EvaluationOptions options;
    options.batched = batched;
    const EpisodeStats st = evaluate_policy(*env, *features, reverse, 100, 1, false, options);
    EXPECT_TRUE(st.interrupted) << batched;
    EXPECT_LT(st.mean_steps, 100) << "stopped long before 100 x 5000 steps";
  }
  detail::g_interrupt_requested.store(false);
}

}  // namespace
}  // namespace cipg
