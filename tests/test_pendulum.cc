#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "envs/pendulum/pendulum.h"

namespace cipg {
namespace {

constexpr double kPi = 3.141592653589793;

PendulumParams quiet() {
  PendulumParams p;
  p.noise_amplitude = 0;
  return p;
}

// eq. 31 at hand-computed points: theta_dd(0, 0, F) = -a F / (4l/3 - a m l).
TEST(Pendulum, DerivativeMatchesEquation31) {
  const PendulumParams p;
  const CartPoleState d = cartpole_derivative(p, {0, 0, 0, 0}, 50.0);
  EXPECT_NEAR(d.theta_dot, -5.0 / (2.0 / 3.0 - 0.1), 1e-12);
  // cart: x_dd = a (F - m l theta_dd)
  EXPECT_NEAR(d.x_dot, 0.1 * (50.0 - 1.0 * d.theta_dot), 1e-12);
  // at theta = pi/4, theta_dot = 2, F = 0
  const double th = kPi / 4, w = 2;
  const double expected = (9.8 * std::sin(th) - 0.1 * 1.0 * w * w * std::sin(2 * th) / 2) /
                          (4 * 0.5 / 3 - 0.1 * 1.0 * std::cos(th) * std::cos(th));
  EXPECT_NEAR(cartpole_derivative(p, {th, w, 0, 0}, 0).theta_dot, expected, 1e-12);
}

// RK4 is fourth order: doubling the substeps divides the one-step error by about 16. The observed
// order log2(e_h / e_{h/2}) is 4.19 for 8 -> 16 and 4.11 for 16 -> 32 substeps (at 1 -> 2 -> 4 -> 8
// it is still above 4.3, outside the asymptotic range); bounds [3.8, 4.3].
TEST(Pendulum, IntegratorConvergesAtFourthOrder) {
  const PendulumParams p;
  const CartPoleState s{1.2, -2.5, 0, 0};
  const double force = 40;
  const CartPoleState exact = cartpole_integrate(p, s, force, 0.1, 8192);
  double previous = 0;
  for (int sub : {8, 16, 32}) {
    const double err = std::fabs(cartpole_integrate(p, s, force, 0.1, sub).theta - exact.theta);
    if (previous > 0) {
      const double order = std::log2(previous / err);
      std::printf("[ integrator ] order %d -> %d substeps: %.3f\n", sub / 2, sub, order);
      EXPECT_GT(order, 3.8) << sub;
      EXPECT_LT(order, 4.3) << sub;
    }
    previous = err;
  }
}

// At the default 2 substeps the one-step error over the training box (|theta| <= pi/2,
// |theta_dot| <= 3, any action with noise) is at most 4.6e-6 rad and 4.7e-5 rad/s over these 5000
// random states and forces against 2048 substeps (4.7e-6 and 4.7e-5 over 20000); bounds 1e-5 and 1e-4. That is ~1/1000 of
// the per-step effect of the +-10 N force noise (~9e-3 rad).
TEST(Pendulum, DefaultSubstepsAreAccurate) {
  const PendulumParams p;
  Rng rng(1);
  double worst_theta = 0, worst_rate = 0;
  for (int i = 0; i < 5000; ++i) {
    const CartPoleState s{rng.uniform(-kPi / 2, kPi / 2), rng.uniform(-3, 3), 0, 0};
    const double force = (rng.uniform_int(3) - 1) * 50 + rng.uniform(-10, 10);
    const CartPoleState a = cartpole_integrate(p, s, force, p.dt, p.substeps);
    const CartPoleState b = cartpole_integrate(p, s, force, p.dt, 2048);
    worst_theta = std::max(worst_theta, std::fabs(a.theta - b.theta));
    worst_rate = std::max(worst_rate, std::fabs(a.theta_dot - b.theta_dot));
  }
  std::printf("[ integrator ] %d substeps, worst one-step error: theta %.3e rad, theta_dot %.3e rad/s\n", p.substeps,
              worst_theta, worst_rate);
  EXPECT_LT(worst_theta, 1e-5);
  EXPECT_LT(worst_rate, 1e-4);
}

// With F = 0 the cart-pole conserves energy and horizontal momentum; RK4's drift is the only
// change. Measured worst drift over 10 s (100 steps) from three swinging starts: energy 4.7e-3 J
// (of m g l = 9.8 J) and momentum 7.0e-4 kg m/s at the default 2 substeps, 1.6e-4 J and
// 3.9e-5 kg m/s at 4, 5.6e-6 J and 2.6e-6 kg m/s at 8. Bounds 10x the default's (5e-2, 7e-3);
// the drift must also shrink at RK4's order (at least 2^3.5 per doubling; measured 2^4.1 to 2^4.9).
TEST(Pendulum, ConservesEnergyAndMomentumWithoutForce) {
  auto drift = [](int substeps, const CartPoleState& start) {
    PendulumParams p = quiet();
    p.failure_angle = 3.2;  // let it swing through the whole test
    p.max_episode_steps = 1000000;
    p.substeps = substeps;
    Pendulum env(p);
    const double state0[4] = {start.theta, start.theta_dot, start.x, start.x_dot};
    env.set_state(state0);
    const double e0 = cartpole_energy(p, start), p0 = cartpole_momentum(p, start);
    double obs[2], st[4];
    std::pair<double, double> worst{0, 0};
    for (int t = 0; t < 100; ++t) {
      env.step(1, obs);  // action 1 = no force
      env.get_state(st);
      const CartPoleState s{st[0], st[1], st[2], st[3]};
      worst.first = std::max(worst.first, std::fabs(cartpole_energy(p, s) - e0));
      worst.second = std::max(worst.second, std::fabs(cartpole_momentum(p, s) - p0));
    }
    return worst;
  };
  const int default_substeps = PendulumParams{}.substeps;
  for (const CartPoleState start : {CartPoleState{0.3, 0.0, 0, 0}, CartPoleState{-1.0, 1.5, 0.2, -0.4},
                                    CartPoleState{1.5, -2.0, 0, 0.3}}) {
    const auto coarse = drift(default_substeps, start), fine = drift(2 * default_substeps, start);
    EXPECT_LT(coarse.first, 5e-2) << "energy drift from theta " << start.theta;
    EXPECT_LT(coarse.second, 7e-3) << "momentum drift from theta " << start.theta;
    EXPECT_GT(std::log2(coarse.first / fine.first), 3.5) << start.theta;
    EXPECT_GT(std::log2(coarse.second / fine.second), 3.5) << start.theta;
  }
}

// Mirroring the state and the action mirrors the trajectory exactly.
TEST(Pendulum, MirrorSymmetry) {
  PendulumParams p = quiet();
  Pendulum a(p), b(p);
  const double s[4] = {0.4, -1.1, 0.25, 0.7};
  const double m[4] = {-0.4, 1.1, -0.25, -0.7};
  a.set_state(s);
  b.set_state(m);
  double oa[2], ob[2];
  const int actions[] = {2, 2, 0, 1, 2, 0, 0, 1};
  for (int act : actions) {
    const StepResult ra = a.step(act, oa);
    const StepResult rb = b.step(2 - act, ob);
    EXPECT_DOUBLE_EQ(oa[0], -ob[0]);
    EXPECT_DOUBLE_EQ(oa[1], -ob[1]);
    EXPECT_EQ(ra.applied_input, -rb.applied_input);
    EXPECT_EQ(ra.terminated, rb.terminated);
  }
}

TEST(Pendulum, FailsBeyondHalfPi) {
  Pendulum env(quiet());
  const double s[4] = {1.5, 3.0, 0, 0};
  env.set_state(s);
  double obs[2];
  const StepResult r = env.step(1, obs);
  EXPECT_GT(std::fabs(obs[0]), kPi / 2);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(r.reward, -1.0);
  const double upright[4] = {0, 0, 0, 0};
  env.set_state(upright);
  const StepResult ok = env.step(1, obs);
  EXPECT_FALSE(ok.terminated);
  EXPECT_EQ(ok.reward, 0.0);
}

TEST(Pendulum, ForceNoiseIsUniformInItsBand) {
  Pendulum env;
  env.seed(3);
  const double s[4] = {0, 0, 0, 0};
  double obs[2], sum = 0, lo = 1e9, hi = -1e9;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    env.set_state(s);
    const double f = env.step(2, obs).applied_input;
    sum += f;
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  EXPECT_GE(lo, 40.0);
  EXPECT_LE(hi, 60.0);
  EXPECT_LT(lo, 40.1);
  EXPECT_GT(hi, 59.9);
  EXPECT_NEAR(sum / n, 50.0, 0.1);  // standard error 10/sqrt(3)/sqrt(n) = 0.04
}

}  // namespace
}  // namespace cipg
