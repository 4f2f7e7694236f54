#include <gtest/gtest.h>

#include <cmath>

#include "envs/mountain_car/mountain_car.h"

namespace cipg {
namespace {

// eq. 33 by hand (computed independently in Python with the same update order):
// forward x3, coast, reverse from (-0.5, 0).
TEST(MountainCar, HandCheckedTrajectory) {
  MountainCar env;
  const double start[2] = {-0.5, 0.0};
  env.set_state(start);
  const int actions[] = {2, 2, 2, 1, 0};
  const double expected[][2] = {{-0.49917684300416926, 0.0008231569958307428},
                                {-0.49753668667935325, 0.0016401563248160246},
                                {-0.4950917969323474, 0.002444889747005863},
                                {-0.4928604490016134, 0.0022313479307339793},
                                {-0.4918593119261084, 0.0010011370755050523}};
  double obs[2];
  for (int t = 0; t < 5; ++t) {
    const StepResult r = env.step(actions[t], obs);
    EXPECT_NEAR(obs[0], expected[t][0], 1e-15) << t;
    EXPECT_NEAR(obs[1], expected[t][1], 1e-15) << t;
    EXPECT_EQ(r.reward, 0.0);
    EXPECT_FALSE(r.done());
    EXPECT_EQ(r.applied_input, actions[t] - 1.0);
  }
}

TEST(MountainCar, LeftWallStopsTheCar) {
  MountainCar env;
  const double s[2] = {-1.19, -0.05};
  env.set_state(s);
  double obs[2];
  const StepResult r = env.step(0, obs);
  EXPECT_EQ(obs[0], -1.2);
  EXPECT_EQ(obs[1], 0.0);
  EXPECT_FALSE(r.terminated);
  // from rest at the wall, forward thrust and gravity (cos(-3.6) < 0 pushes right) move it away
  const StepResult r2 = env.step(2, obs);
  EXPECT_GT(obs[1], 0.0);
  EXPECT_FALSE(r2.terminated);
}

TEST(MountainCar, ReachingTheGoalTerminatesWithReward) {
  MountainCar env;
  const double s[2] = {0.49, 0.05};
  env.set_state(s);
  double obs[2];
  const StepResult r = env.step(1, obs);
  EXPECT_EQ(obs[0], 0.5);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(r.reward, 1.0);
}

TEST(MountainCar, SpeedIsClipped) {
  MountainCar env;
  const double s[2] = {-0.52, 0.07};  // at the valley bottom gravity is ~0, thrust would exceed the bound
  env.set_state(s);
  double obs[2];
  env.step(2, obs);
  EXPECT_LE(obs[1], 0.07);
  EXPECT_GE(obs[1], 0.069);
}

TEST(MountainCar, CoastingFromTheValleyNeverReachesTheGoal) {
  MountainCarParams p;
  p.max_episode_steps = 2000;
  MountainCar env(p);
  const double s[2] = {-0.5, 0.0};
  env.set_state(s);
  double obs[2];
  StepResult r;
  double lo = 0, hi = -1;
  do {
    r = env.step(1, obs);
    lo = std::min(lo, obs[0]);
    hi = std::max(hi, obs[0]);
  } while (!r.done());
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  // frictionless oscillation about the valley bottom x = -pi/6
  EXPECT_LT(hi, 0.0);
  EXPECT_GT(lo, -1.2);
}

}  // namespace
}  // namespace cipg
