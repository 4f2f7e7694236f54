#include <gtest/gtest.h>

#include <cmath>

#include "envs/chain_walk/chain_walk.h"

namespace cipg {
namespace {

ChainParams with_timing(ChainParams::RewardTiming t) {
  ChainParams p;
  p.reward_timing = t;
  return p;
}

TEST(ChainWalk, TransitionRowsSumToOne) {
  ChainWalk env;
  const ChainTabular m = env.tabular();
  for (int a = 0; a < 2; ++a) {
    EXPECT_EQ(m.transition[a].rows(), 20);
    EXPECT_LT((m.transition[a].rowwise().sum() - Eigen::VectorXd::Ones(20)).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_GE(m.transition[a].minCoeff(), 0.0);
  }
}

// V* of the chain as our reading of the paper gives it (3 decimals; docs/models.md).
TEST(ChainWalk, OptimalValueMatchesTheSpec) {
  const double gamma = 0.9;
  const Eigen::VectorXd entered = chain_optimal_value(ChainWalk(with_timing(ChainParams::RewardTiming::kEntered)).tabular(), gamma);
  const Eigen::VectorXd left = chain_optimal_value(ChainWalk(with_timing(ChainParams::RewardTiming::kLeft)).tabular(), gamma);
  EXPECT_NEAR(entered(0), 8.914, 5e-4);
  EXPECT_NEAR(entered(9), 3.202, 5e-4);
  EXPECT_NEAR(left(0), 9.023, 5e-4);
  EXPECT_NEAR(left(9), 2.882, 5e-4);
  for (int s = 0; s < 20; ++s) {
    EXPECT_NEAR(entered(s), entered(19 - s), 1e-12);  // mirror symmetry
    EXPECT_NEAR(left(s), left(19 - s), 1e-12);
  }
}

// The optimal policy's value satisfies the Bellman optimality equation, so it is optimal.
TEST(ChainWalk, OptimalValueSatisfiesBellmanOptimality) {
  for (auto timing : {ChainParams::RewardTiming::kEntered, ChainParams::RewardTiming::kLeft}) {
    const ChainTabular m = ChainWalk(with_timing(timing)).tabular();
    const Eigen::VectorXd v = chain_optimal_value(m, 0.9);
    const Eigen::VectorXd q_left = m.reward[kChainLeft] + 0.9 * m.transition[kChainLeft] * v;
    const Eigen::VectorXd q_right = m.reward[kChainRight] + 0.9 * m.transition[kChainRight] * v;
    EXPECT_LT((q_left.cwiseMax(q_right) - v).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// Monte-Carlo returns of the optimal policy agree with V* within 4 standard errors.
TEST(ChainWalk, OptimalValueMatchesMonteCarlo) {
  ChainParams p;
  p.max_episode_steps = 250;  // 0.9^250 ~ 4e-12: truncation bias is negligible
  ChainWalk env(p);
  const Eigen::VectorXd v = chain_optimal_value(env.tabular(), 0.9);
  env.seed(2024);
  double obs[1];
  const int episodes = 3000;
  for (int s : {1, 5, 10, 11, 20}) {
    double sum = 0, sum_sq = 0;
    for (int e = 0; e < episodes; ++e) {
      const double start = s;
      env.set_state({&start, 1});
      double ret = 0, discount = 1;
      StepResult r;
      do {
        double current[1];
        env.get_state({current, 1});
        const int a = current[0] <= 10 ? kChainLeft : kChainRight;
        r = env.step(a, {obs, 1});
        ret += discount * r.reward;
        discount *= 0.9;
      } while (!r.done());
      sum += ret;
      sum_sq += ret * ret;
    }
    const double mean = sum / episodes;
    const double stderr_mean = std::sqrt((sum_sq / episodes - mean * mean) / episodes);
    EXPECT_NEAR(mean, v(s - 1), 4 * stderr_mean) << "state " << s;
  }
}

// set_state + step draws next states with the tabular model's probabilities.
TEST(ChainWalk, EmpiricalTransitionsMatchTheTabularModel) {
  ChainWalk env;
  const ChainTabular m = env.tabular();
  env.seed(5);
  const int n = 40000;
  double obs[1];
  for (int s : {1, 2, 10, 20}) {
    for (int a = 0; a < 2; ++a) {
      Eigen::VectorXd counts = Eigen::VectorXd::Zero(20);
      double reward_sum = 0;
      for (int i = 0; i < n; ++i) {
        const double start = s;
        env.set_state({&start, 1});
        reward_sum += env.step(a, {obs, 1}).reward;
        counts(static_cast<int>(obs[0]) - 1) += 1;
      }
      const Eigen::VectorXd freq = counts / n;
      // binomial standard error of p = 0.9 at n = 40000 is 1.5e-3; allow 5 of them
      EXPECT_LT((freq - m.transition[a].row(s - 1).transpose()).cwiseAbs().maxCoeff(), 7.5e-3) << s << "," << a;
      EXPECT_NEAR(reward_sum / n, m.reward[a](s - 1), 7.5e-3);
    }
  }
}

TEST(ChainWalk, RewardTimingConventions) {
  double obs[1];
  ChainParams sure;
  sure.success_probability = 1.0;
  for (auto timing : {ChainParams::RewardTiming::kEntered, ChainParams::RewardTiming::kLeft}) {
    sure.reward_timing = timing;
    ChainWalk env(sure);
    const double two = 2, one = 1;
    env.set_state({&two, 1});
    const double into_end = env.step(kChainLeft, {obs, 1}).reward;  // 2 -> 1
    EXPECT_EQ(obs[0], 1);
    env.set_state({&one, 1});
    const double out_of_end = env.step(kChainRight, {obs, 1}).reward;  // 1 -> 2
    EXPECT_EQ(obs[0], 2);
    const bool entered = timing == ChainParams::RewardTiming::kEntered;
    EXPECT_EQ(into_end, entered ? 1.0 : 0.0);
    EXPECT_EQ(out_of_end, entered ? 0.0 : 1.0);
    env.set_state({&one, 1});
    EXPECT_EQ(env.step(kChainLeft, {obs, 1}).reward, 1.0);  // clipped at the end: stays at 1
    EXPECT_EQ(obs[0], 1);
  }
}

}  // namespace
}  // namespace cipg
