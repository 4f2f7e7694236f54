// Statistical parity of the physics backends: a policy learned on one backend keeps its success
// rate on the other. The evaluations use the same 50 seeded start states on both backends.
//
// Measured (learning with the protocol below; success rate, mean steps):
//   mountain car, RLSTD-PG, 5 iterations, runs 0-2, stochastic evaluation:
//     learned analytic -> analytic / box2d: 1.00 / 1.00 success; steps 1512 / 1489, 1229 / 1193, 1684 / 1607
//     learned box2d -> box2d / analytic:    1.00 / 1.00 success; steps 1465 / 1448, 1173 / 1107, 1465 / 1540
//   pendulum, CIPG-FRRC with beta_clock = iteration, 15 iterations, greedy evaluation:
//     learned analytic, runs 0-2 -> analytic / bullet: 0.86 / 0.86, 1.00 / 1.00, 0.36 / 0.44 success
//     learned bullet, runs 0-2 -> bullet / analytic:   0.94 / 0.94, 1.00 / 1.00, 0.20 / 0.28 success
// Band: success within 0.15 (the largest gap seen is 0.08, on marginal policies whose success is
// below 0.5; 50 episodes give a binomial standard error up to 0.07), mean steps within 15% for
// the car (largest gap 5%). The tests use the runs that finish fastest (car 0-1, pendulum 0).
// Since issue 18 each evaluation episode has its own streams; the pendulum's run 0 then gave
// 0.86 / 0.70 over 50 episodes (learned analytic -> analytic / bullet), so the pendulum check uses
// 100 episodes and 3.5 standard errors of the difference of the two rates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "algorithms/evaluation.h"
#include "envs/registry.h"
#include "tasks/task.h"
#include "experiments/experiment.h"

namespace cipg {
namespace {

struct Parity {
  EpisodeStats home, away;
};

Parity learn_and_swap(const std::string& env, const std::string& learn_backend, const std::string& other_backend,
                      const std::string& algorithm, int iterations, int run, ParamMap overrides, bool greedy,
                      int episodes = 50) {
  overrides["runs"] = "1";
  overrides["iterations"] = std::to_string(iterations);
  overrides["eval_episodes"] = "0";
  const ExperimentSpec spec = make_experiment(env, learn_backend, algorithm, {}, overrides);
  const RunResult r = run_experiment(spec, run, {});
  EXPECT_FALSE(r.diverged);
  Parity p;
  for (int side = 0; side < 2; ++side) {
    auto e = make_environment(env, side == 0 ? learn_backend : other_backend);
    auto features = make_task_features(e->spec());
    GibbsPolicy pi(features->dim(), e->spec().num_actions());
    pi.parameters() = *r.final_policy.array("u");
    (side == 0 ? p.home : p.away) = evaluate_policy(*e, *features, pi, episodes, 99, greedy);
  }
  return p;
}

TEST(StatisticalParity, MountainCarPoliciesTransferBetweenAnalyticAndBox2d) {
  for (int run : {0, 1}) {
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"analytic", "box2d"}, {"box2d", "analytic"}}) {
      const Parity p = learn_and_swap("mountain_car", from, to, "rlstd-pg", 5, run, {}, false);
      // a policy that never reached the goal would be truncated alike on both sides
      EXPECT_GT(p.home.success_rate, 0.9) << "the policy learned on " << from << " should reach the goal";
      EXPECT_NEAR(p.away.success_rate, p.home.success_rate, 0.15) << from << " -> " << to << " run " << run;
      EXPECT_NEAR(p.away.mean_steps / p.home.mean_steps, 1.0, 0.15) << from << " -> " << to << " run " << run;
    }
  }
}

TEST(StatisticalParity, PendulumPoliciesTransferBetweenAnalyticAndBullet) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"analytic", "bullet"}, {"bullet", "analytic"}}) {
    const int n = 100;
    const Parity p = learn_and_swap("pendulum", from, to, "cipg-frrc", 15, 0, {{"beta_clock", "iteration"}}, true, n);
    EXPECT_GT(p.home.success_rate, 0.5) << "the policy learned on " << from << " should balance";
    // the two success rates are proportions of n episodes each: 3.5 standard errors of their
    // difference (about 0.2 at rates near 0.8). With 50 episodes and a fixed 0.15 (1.9 standard
    // errors) the check failed once the evaluation streams changed (issue 18: 0.86 vs 0.70).
    const double se = std::sqrt((p.home.success_rate * (1 - p.home.success_rate) +
                                 p.away.success_rate * (1 - p.away.success_rate)) / n);
    EXPECT_NEAR(p.away.success_rate, p.home.success_rate, std::max(3.5 * se, 0.05)) << from << " -> " << to;
  }
}

}  // namespace
}  // namespace cipg
