// Parity of the Bullet backends of Gymnasium's classic-control tasks with the physics they
// simulate: the Bullet cart-pole (envs/bullet/cartpole.h) and acrobot (envs/bullet/acrobot.h)
// against converged integrations of the analytic models' equations of motion (classical RK4 with
// fine steps), next to the error the Gymnasium definitions themselves carry (CartPole-v1's explicit
// Euler step of tau = 0.02 s, Acrobot-v1's single RK4 step of dt = 0.2 s).
//
// Where the tolerances come from: Bullet advances a control step as `substeps` semi-implicit Euler
// steps of h = step / substeps, whose error is first order in h; halving h halves every error
// (ratio 2; a second-order method would give 4, a floor such as leftover damping ratios toward 1).
// Each test states its measured figure next to its bound; the figures are deterministic (fixed
// seeds, fixed sequences, no noise), so a bound only trips when the physics changes. Bounds that are
// not a derived ratio or requirement follow the suite's rule (docs/physics.md): about 10x the
// measured residual, one significant digit. The default substeps of both backends are set by a
// requirement (the *OneStepErrorIsBelow* tests): the coarsest Bullet step whose worst one-step error
// over the training states is below the Gymnasium definition's own, so the engine adds less error
// than the task already carries.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "envs/acrobot/acrobot.h"
#include "envs/bullet/acrobot.h"
#include "envs/bullet/cartpole.h"
#include "envs/cartpole/cartpole.h"
#include "envs/pendulum/pendulum.h"

namespace cipg {
namespace {

constexpr double kPi = 3.141592653589793;
using State = std::array<double, 4>;

/// Largest |difference| per state component and the steps compared.
struct Deviation {
  State worst{0, 0, 0, 0};
  int compared = 0;

  void add(const State& a, const State& b, bool angles_modulo_turns = false) {
    for (size_t k = 0; k < 4; ++k) {
      double d = a[k] - b[k];
      if (angles_modulo_turns && k < 2) d = std::remainder(d, 2 * kPi);  // a wrap moves an angle by whole turns
      worst[k] = std::max(worst[k], std::fabs(d));
    }
    ++compared;
  }
  double ratio_min(const Deviation& finer) const {
    double r = 1e300;
    for (size_t k = 0; k < 4; ++k) r = std::min(r, worst[k] / finer.worst[k]);
    return r;
  }
  double ratio_max(const Deviation& finer) const {
    double r = 0;
    for (size_t k = 0; k < 4; ++k) r = std::max(r, worst[k] / finer.worst[k]);
    return r;
  }
};

std::string text(const Deviation& d) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.3e %.3e %.3e %.3e", d.worst[0], d.worst[1], d.worst[2], d.worst[3]);
  return buf;
}

State get_state(const Environment& env) {
  State s;
  env.get_state(s);
  return s;
}

/// One control step of a reference model: the next state and whether it is terminal.
using ReferenceStep = std::function<State(const State&, int action, bool& terminated)>;

/// Runs `actions` from `start` on the reference and on `sim`, comparing the states of every step
/// that leaves both non-terminal (a terminal state is never bootstrapped from), up to the first
/// terminal state of either; `disagreements` counts the sequences on which they terminate on
/// different steps.
void track(const ReferenceStep& ref, Environment& sim, const State& start, const std::vector<int>& actions,
           bool angles_modulo_turns, Deviation& d, int& disagreements) {
  State r = start;
  sim.set_state(start);
  std::vector<double> obs(static_cast<size_t>(sim.spec().observation.dim()));  // step checks the size
  for (int a : actions) {
    bool ref_done = false;
    r = ref(r, a, ref_done);
    const bool sim_done = sim.step(a, obs).terminated;
    if (ref_done != sim_done) ++disagreements;
    if (ref_done || sim_done) return;
    d.add(r, get_state(sim), angles_modulo_turns);
  }
}

// ------------------------------------------------------------------------------------------------
// Cart-pole (Gymnasium CartPole-v1)
// ------------------------------------------------------------------------------------------------

/// The paper pendulum's parameters with Gymnasium's constants: the same equations of motion
/// (envs/cartpole/cartpole.h), so pendulum.h's RK4 integrates the Gymnasium cart-pole's exact motion.
PendulumParams as_pendulum(const CartPoleParams& c) {
  PendulumParams p;
  p.gravity = c.gravity;
  p.pole_mass = c.pole_mass;
  p.cart_mass = c.cart_mass;
  p.half_length = c.half_length;
  return p;
}

/// The converged reference: RK4 with 64 substeps of 0.3125 ms over the control step (its own error
/// against 128 substeps: below 1e-13 in every component over the one-step states, measured 2.0e-14).
CartPoleState cartpole_exact(const CartPoleParams& p, const CartPoleState& s, double force) {
  return cartpole_integrate(as_pendulum(p), s, force, p.tau, 64);
}

State gym_state(const CartPoleState& s) { return {s.x, s.x_dot, s.theta, s.theta_dot}; }

BulletCartPoleParams bullet_cartpole_params(int substeps = -1) {
  BulletCartPoleParams p;
  if (substeps > 0) p.substeps = substeps;
  return p;
}

/// The training states of the cart-pole box: 2000 draws of cartpole_sample_state (seeded), each with
/// a seeded action, and its 8 corners in (x_dot, theta, theta_dot) at x = 0 (x does not enter the
/// dynamics), each with both actions.
std::vector<std::pair<State, int>> cartpole_one_step_states() {
  const CartPoleParams p;
  std::vector<std::pair<State, int>> out;
  Rng rng(7);
  for (int i = 0; i < 2000; ++i) {
    State s;
    CartPoleRules::sample_state(p, rng, s);
    out.push_back({s, rng.uniform_int(2)});
  }
  for (double v : {-p.sample_velocity_range, p.sample_velocity_range})
    for (double th : {-p.theta_threshold, p.theta_threshold})
      for (double w : {-p.sample_rate_range, p.sample_rate_range})
        for (int a : {0, 1}) out.push_back({State{0, v, th, w}, a});
  return out;
}

/// Worst one-step deviation from the exact motion over the training states, for Bullet at
/// `substeps` (or, with substeps = 0, for the analytic CartPole-v1 step).
Deviation cartpole_one_step(int substeps) {
  const CartPoleParams gym;
  BulletCartPole sim(bullet_cartpole_params(std::max(substeps, 1)));
  Deviation d;
  double obs[4];
  for (const auto& [s, a] : cartpole_one_step_states()) {
    const CartPoleState start = read_gym_cartpole_state(s);
    const double force = cartpole_force(gym, a);
    const State exact = gym_state(cartpole_exact(gym, start, force));
    if (substeps == 0) {
      d.add(gym_state(cartpole_step(gym, start, force)), exact);
    } else {
      sim.set_state(s);
      sim.step(a, obs);
      d.add(get_state(sim), exact);
    }
  }
  return d;
}

// The reference is the Gymnasium cart-pole's own equations: pendulum.h's derivative with
// Gymnasium's constants gives the accelerations of CartPole-v1's step (recovered from one explicit
// Euler step as (x_dot' - x_dot) / tau) to rounding: measured 1.6e-14 m/s^2 (rad/s^2) on
// accelerations of order 10; bound 2e-13 (10x).
TEST(BulletCartPoleParity, ReferenceIntegratesGymnasiumsEquations) {
  const CartPoleParams gym;
  const PendulumParams p = as_pendulum(gym);
  double worst = 0;
  for (const auto& [s, a] : cartpole_one_step_states()) {
    const CartPoleState start = read_gym_cartpole_state(s);
    const double force = cartpole_force(gym, a);
    const CartPoleState euler = cartpole_step(gym, start, force);
    const CartPoleState d = cartpole_derivative(p, start, force);
    worst = std::max(worst, std::fabs((euler.x_dot - start.x_dot) / gym.tau - d.x_dot));
    worst = std::max(worst, std::fabs((euler.theta_dot - start.theta_dot) / gym.tau - d.theta_dot));
  }
  std::printf("[ parity ] cartpole reference accelerations vs CartPole-v1: %.3e\n", worst);
  EXPECT_LT(worst, 2e-13);
}

// With one substep Bullet's btMultiBody step is exactly one semi-implicit Euler step of the
// Gymnasium equations (rates first, then positions with the new rates): it reproduces the analytic
// model with Gymnasium's kinematics_integrator = "semi-implicit euler" to rounding over the training
// states. No model-form gap is left between Bullet's cart-pole and Gymnasium's, only the integrator.
// Measured (x, x_dot, theta, theta_dot) 2.2e-16, 4.4e-16, 5.6e-17, 4.4e-16; bound 5e-15 (10x).
TEST(BulletCartPoleParity, OneSubstepIsGymnasiumsSemiImplicitEuler) {
  CartPoleParams semi;
  semi.integrator = CartPoleIntegrator::kSemiImplicitEuler;
  BulletCartPole sim(bullet_cartpole_params(1));
  Deviation d;
  double obs[4];
  for (const auto& [s, a] : cartpole_one_step_states()) {
    sim.set_state(s);
    sim.step(a, obs);
    d.add(get_state(sim), gym_state(cartpole_step(semi, read_gym_cartpole_state(s), cartpole_force(semi, a))));
  }
  std::printf("[ parity ] bullet cartpole 1 substep vs semi-implicit Euler: %s\n", text(d).c_str());
  for (double w : d.worst) EXPECT_LT(w, 5e-15);
}

// The requirement that sets the default substeps: Bullet's worst one-step deviation from the exact
// motion over the training states stays below CartPole-v1's own (its explicit Euler step against the
// same exact motion), component by component, so the engine adds less error than the task's
// definition already has. Derivation: under an acceleration a, n semi-implicit substeps move a
// position by tau v + tau^2 a (n + 1) / (2n), explicit Euler by tau v: errors tau^2 a / (2n) and
// -tau^2 a / 2, ratio 1/n (the same for the rates, from a left Riemann sum over n points vs one).
// Measured over 2016 states, worst errors (x, x_dot, theta, theta_dot): CartPole-v1 1.974e-3 m,
// 4.58e-4 m/s, 3.524e-3 rad, 1.118e-2 rad/s; Bullet at 1 substep the same to 4 digits (ratio 1.000:
// a tie, not below); at the default 2 substeps 9.87e-4, 2.32e-4, 1.755e-3, 5.58e-3 (ratios 0.500,
// 0.507, 0.498, 0.499). Checked: below CartPole-v1's, and within [0.45, 0.55] of the derived 1/2.
TEST(BulletCartPoleParity, OneStepErrorIsBelowCartPoleV1s) {
  const Deviation gym = cartpole_one_step(0);
  const Deviation one = cartpole_one_step(1);
  const Deviation d = cartpole_one_step(BulletCartPoleParams{}.substeps);
  std::printf("[ parity ] cartpole one-step vs exact: CartPole-v1 %s | bullet 1 substep %s | default %d: %s\n",
              text(gym).c_str(), text(one).c_str(), BulletCartPoleParams{}.substeps, text(d).c_str());
  EXPECT_EQ(BulletCartPoleParams{}.substeps, 2);
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_LT(d.worst[k], gym.worst[k]) << k;
    EXPECT_GT(d.worst[k] / gym.worst[k], 0.45) << k;
    EXPECT_LT(d.worst[k] / gym.worst[k], 0.55) << k;
    EXPECT_GT(one.worst[k] / gym.worst[k], 0.95) << k;  // one substep ties: why it is not the default
  }
}

// First order: doubling the substeps halves the one-step error. Measured ratios e(n) / e(2n) for
// n = 2, 4, 8, 16 over the four components: 1.985-2.003, 1.992-2.000, 1.996-2.000, 1.998-2.000;
// bound [1.8, 2.2].
TEST(BulletCartPoleParity, ErrorIsFirstOrderInTheSubstep) {
  Deviation previous = cartpole_one_step(2);
  for (int substeps : {4, 8, 16, 32}) {
    const Deviation d = cartpole_one_step(substeps);
    std::printf("[ parity ] bullet cartpole substeps %d -> %d: error ratio %.3f..%.3f\n", substeps / 2, substeps,
                previous.ratio_min(d), previous.ratio_max(d));
    EXPECT_GT(previous.ratio_min(d), 1.8) << substeps;
    EXPECT_LT(previous.ratio_max(d), 2.2) << substeps;
    previous = d;
  }
}

/// Action sequences of 50 steps (1 s): alternating (both phases), pairs, seeded random, and two
/// bang-bang balancing rules (push right when a weighted sum of the state is positive) run on the
/// exact model and recorded.
std::vector<std::vector<int>> cartpole_sequences(const State& start) {
  const CartPoleParams p;
  std::vector<int> alternate, alternate_right, pairs, random;
  for (int t = 0; t < 50; ++t) {
    alternate.push_back(t % 2);
    alternate_right.push_back(1 - t % 2);
    pairs.push_back((t / 2) % 2);
  }
  Rng rng(5);
  for (int t = 0; t < 50; ++t) random.push_back(rng.uniform_int(2));
  std::vector<std::vector<int>> s{alternate, alternate_right, pairs, random};
  // bang-bang balancing rules on the pole alone and on the pole and the cart, closed on the exact model
  for (const std::array<double, 4>& gain : {std::array<double, 4>{0, 0, 1, 0.3}, std::array<double, 4>{0.05, 0.1, 1, 0.5}}) {
    CartPoleState r = read_gym_cartpole_state(start);
    std::vector<int> balance;
    for (int t = 0; t < 50; ++t) {
      balance.push_back(gain[0] * r.x + gain[1] * r.x_dot + gain[2] * r.theta + gain[3] * r.theta_dot > 0 ? 1 : 0);
      r = cartpole_exact(p, r, cartpole_force(p, balance.back()));
    }
    s.push_back(balance);
  }
  return s;
}

/// Start states (x, x_dot, theta, theta_dot): CartPole-v1 starts (inside U[-0.05, 0.05]) and two
/// further inside the box.
const std::vector<State> kCartPoleStarts = {{0, 0, 0, 0},      {0.03, -0.02, 0.04, -0.01}, {-0.05, 0.05, -0.05, 0.05},
                                            {0.02, 0.04, -0.03, 0.02}, {0.5, -0.3, 0.1, -0.4},   {-1.0, 0.5, -0.1, 0.3}};

/// True when the exact motion under `actions` from `start` stays within 3/4 of both failure limits
/// (12 deg, 2.4 m), so that neither model's termination can interfere with the comparison.
bool off_the_failure_boundary(const State& start, const std::vector<int>& actions) {
  const CartPoleParams p;
  CartPoleState s = read_gym_cartpole_state(start);
  for (int a : actions) {
    s = cartpole_exact(p, s, cartpole_force(p, a));
    if (std::fabs(s.theta) > 0.75 * p.theta_threshold || std::fabs(s.x) > 0.75 * p.x_threshold) return false;
  }
  return true;
}

/// Open-loop tracking over the sequences off the failure boundary, Bullet (or CartPole-v1 with
/// substeps = 0) vs the exact motion; `sequences` counts them.
Deviation cartpole_tracking(int substeps, int& disagreements, int& sequences) {
  const CartPoleParams gym;
  BulletCartPole sim(bullet_cartpole_params(std::max(substeps, 1)));
  CartPole analytic(gym);
  Environment& env = substeps == 0 ? static_cast<Environment&>(analytic) : sim;
  const ReferenceStep exact = [&](const State& s, int a, bool& terminated) {
    const CartPoleState n = cartpole_exact(gym, read_gym_cartpole_state(s), cartpole_force(gym, a));
    terminated = cartpole_failed(gym, n);
    return gym_state(n);
  };
  Deviation d;
  disagreements = 0;
  sequences = 0;
  for (const State& start : kCartPoleStarts)
    for (const auto& actions : cartpole_sequences(start)) {
      if (!off_the_failure_boundary(start, actions)) continue;
      track(exact, env, start, actions, false, d, disagreements);
      ++sequences;
    }
  return d;
}

// Open-loop tracking over the 1 s sequences whose exact motion stays within 3/4 of the failure
// limits (14 of the 36, 700 steps). The upright pole is unstable (growth rate
// sqrt(g / (l (4/3 - m/(m+M)))) = 3.97/s), so the one-step errors are amplified along a sequence,
// linearly in their size: the tracking error stays first order in the substep. Measured worst
// (x, x_dot, theta, theta_dot): default 2 substeps 2.9e-3 m, 9.5e-3 m/s, 5.5e-2 rad, 0.21 rad/s;
// 4 substeps 1.4e-3, 4.8e-3, 2.7e-2, 0.105 (ratios 2.01, 1.99, 2.02, 2.00); 64 substeps 9.0e-5,
// 3.0e-4, 1.7e-3, 6.6e-3. CartPole-v1's own explicit Euler: 3.6e-3, 7.1e-3, 4.3e-2, 0.15 -- in
// the rates Bullet's default tracks the exact motion less closely than CartPole-v1 although its
// one-step error is half (explicit Euler's position and rate errors partly cancel along these
// sequences); 4 substeps are below CartPole-v1 in every component. Bounds: ratio default -> 2x
// substeps in [1.8, 2.2]; at 64 substeps 10x the measured; no sequence terminates in either model.
TEST(BulletCartPoleParity, TracksTheExactMotionOffTheFailureBoundary) {
  const int n = BulletCartPoleParams{}.substeps;
  int dis_gym = 0, dis_default = 0, dis_half = 0, dis_fine = 0, sequences = 0;
  const Deviation gym = cartpole_tracking(0, dis_gym, sequences);
  const Deviation d = cartpole_tracking(n, dis_default, sequences);
  const Deviation half = cartpole_tracking(2 * n, dis_half, sequences);
  const Deviation fine = cartpole_tracking(64, dis_fine, sequences);
  std::printf("[ parity ] cartpole %d sequences of 1 s (%d steps) vs exact: CartPole-v1 %s | bullet default %s | "
              "2x substeps %s | 64 substeps %s; termination disagreements %d %d %d %d\n",
              sequences, d.compared, text(gym).c_str(), text(d).c_str(), text(half).c_str(), text(fine).c_str(),
              dis_gym, dis_default, dis_half, dis_fine);
  EXPECT_GE(sequences, 10);
  EXPECT_EQ(d.compared, 50 * sequences);
  EXPECT_GT(d.ratio_min(half), 1.8);
  EXPECT_LT(d.ratio_max(half), 2.2);
  const State fine_bound{9e-4, 3e-3, 2e-2, 7e-2};  // 10x the measured figures
  for (size_t k = 0; k < 4; ++k) EXPECT_LT(fine.worst[k], fine_bound[k]) << k;
  for (int dis : {dis_gym, dis_default, dis_half, dis_fine}) EXPECT_EQ(dis, 0);
}

// Sign conventions (Gymnasium's theta_dd has -cos(th) F / (m+M)): action 1 pushes the cart toward +x
// and tips the upright pole toward -theta; a pole leaning toward +theta falls further that way.
TEST(BulletCartPole, SignConventions) {
  BulletCartPole env;
  double obs[4];
  const State upright{0, 0, 0, 0};
  env.set_state(upright);
  const StepResult r = env.step(1, obs);
  EXPECT_EQ(r.applied_input, 10.0);
  EXPECT_GT(obs[0], 0.0);  // x
  EXPECT_GT(obs[1], 0.0);  // x_dot
  EXPECT_LT(obs[2], 0.0);  // theta
  EXPECT_LT(obs[3], 0.0);  // theta_dot
  env.set_state(upright);
  EXPECT_EQ(env.step(0, obs).applied_input, -10.0);
  EXPECT_LT(obs[0], 0.0);
  EXPECT_GT(obs[2], 0.0);
  const State leaning{0, 0, 0.1, 0};
  BulletCartPoleParams no_force;
  no_force.force_magnitude = 0;
  BulletCartPole free(no_force);
  free.set_state(leaning);
  free.step(0, obs);
  EXPECT_GT(obs[2], 0.1);
  EXPECT_GT(obs[3], 0.0);
  EXPECT_LT(obs[1], 0.0);  // the cart recoils as the pole falls toward +x
}

/// Worst energy (J) and horizontal momentum (kg m/s) error over 10 s of free swinging (F = 0, the
/// limits moved out of the way so that the pole swings through the bottom).
std::pair<double, double> cartpole_free_swing(int substeps) {
  BulletCartPoleParams p = bullet_cartpole_params(substeps);
  p.force_magnitude = 0;
  p.theta_threshold = 1.5;
  p.x_threshold = 1e6;
  BulletCartPole env(p);
  const PendulumParams pp = as_pendulum(p);
  const State start{0.1, -0.2, 1.0, 0.5};  // (x, x_dot, theta, theta_dot)
  env.set_state(start);
  const CartPoleState s0 = read_gym_cartpole_state(start);
  const double e0 = cartpole_energy(pp, s0), m0 = cartpole_momentum(pp, s0);
  double obs[4], worst_e = 0, worst_m = 0, farthest = 0;
  for (int t = 0; t < 500; ++t) {
    env.step(0, obs);
    // the state, not the observation: past theta_threshold the steps are terminal, and a terminal
    // observation beyond the observation box is reported at its edge (envs/environment.h)
    const CartPoleState s = read_gym_cartpole_state(get_state(env));
    worst_e = std::max(worst_e, std::fabs(cartpole_energy(pp, s) - e0));
    worst_m = std::max(worst_m, std::fabs(cartpole_momentum(pp, s) - m0));
    farthest = std::max(farthest, std::fabs(s.theta));
  }
  EXPECT_GT(farthest, 3.0) << "the pole swings through the bottom";
  return {worst_e, worst_m};
}

// No damping, no friction: with F = 0 energy and horizontal momentum are constants of the motion.
// Semi-implicit Euler is symplectic: its energy error stays in a band of width O(h) with no secular
// drift, and the momentum error is O(h) too, so both halve with the substep (no drift: a drift would
// grow with the 10 s and not halve; damping would leave a floor, ratio toward 1). Measured over 10 s
// at 2, 4, 8 substeps: energy 1.95e-2, 9.8e-3, 4.9e-3 J (E0 = 0.288 J; the potential spans +-0.49 J);
// momentum 2.0e-2, 1.0e-2, 5.0e-3 kg m/s. Bounds: ratios e(n) / e(2n) in [1.7, 2.3] (the pendulum
// test's, docs/physics.md; measured 1.98, 1.99, 2.00, 2.00), and the default's band below 10x the
// measured (0.2 J, 0.2 kg m/s).
TEST(BulletCartPole, ConservesEnergyAndMomentumWithoutForce) {
  const auto [e2, m2] = cartpole_free_swing(2);
  const auto [e4, m4] = cartpole_free_swing(4);
  const auto [e8, m8] = cartpole_free_swing(8);
  const double e0 = cartpole_energy(as_pendulum(CartPoleParams{}), read_gym_cartpole_state(State{0.1, -0.2, 1.0, 0.5}));
  std::printf("[ parity ] bullet cartpole free swing 10 s, E0 %.3f J: energy %.3e %.3e %.3e J, momentum %.3e %.3e %.3e "
              "kg m/s at 2, 4, 8 substeps\n",
              e0, e2, e4, e8, m2, m4, m8);
  for (double ratio : {e2 / e4, e4 / e8, m2 / m4, m4 / m8}) {
    EXPECT_GT(ratio, 1.7);
    EXPECT_LT(ratio, 2.3);
  }
  EXPECT_LT(e2, 0.2);
  EXPECT_LT(m2, 0.2);
}

// set_state writes the joint coordinates exactly and get_state reads them back bit for bit; a
// repeated set_state + step reproduces the step bit for bit (no solver history survives set_state).
// Termination and reward are the analytic model's rules on Bullet's state.
TEST(BulletCartPole, SetStateRoundTripAndTheAnalyticRules) {
  BulletCartPole env;
  Rng rng(11);
  double obs[4], again[4];
  for (int i = 0; i < 200; ++i) {
    State s;
    env.sample_state(rng, s);
    env.set_state(s);
    EXPECT_EQ(get_state(env), s);
    env.observe(obs);
    EXPECT_EQ(State({obs[0], obs[1], obs[2], obs[3]}), s);
    const int a = rng.uniform_int(2);
    const StepResult r = env.step(a, obs);
    env.set_state(s);
    env.step(a, again);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(obs[k], again[k]);
    EXPECT_EQ(r.terminated, cartpole_failed(env.params(), read_gym_cartpole_state(obs)));
    EXPECT_EQ(r.reward, 1.0);
  }
  EXPECT_EQ(env.spec().id, "cartpole");
  EXPECT_EQ(env.spec().backend, "bullet");
  EXPECT_EQ(env.spec().num_actions(), 2);
  EXPECT_EQ(env.spec().max_episode_steps, 500);
}

TEST(BulletCartPole, ListsTheAnalyticParametersPlusSubsteps) {
  ParamList analytic, bullet;
  CartPoleParams a;
  BulletCartPoleParams b;
  a.bind(analytic);
  b.bind(bullet);
  for (const auto& s : analytic.specs()) EXPECT_TRUE(bullet.has(s.name)) << s.name;
  EXPECT_TRUE(bullet.has("substeps"));
  EXPECT_EQ(bullet.specs().size(), analytic.specs().size() + 1);
  EXPECT_THROW(make_params<BulletCartPoleParams>({{"substeps", "0"}}, "test"), InputError);
  b.integrator = CartPoleIntegrator::kSemiImplicitEuler;
  EXPECT_THROW(BulletCartPole{b}, InputError);
}

// ------------------------------------------------------------------------------------------------
// Acrobot (Gymnasium Acrobot-v1)
// ------------------------------------------------------------------------------------------------

State acrobot_array(const AcrobotState& s) { return {s.theta1, s.theta2, s.dtheta1, s.dtheta2}; }

/// Classical RK4 of the analytic derivative over `duration` with `steps` steps (no wrap, no clip).
AcrobotState acrobot_fine(const AcrobotParams& p, AcrobotState s, double torque, double duration, int steps) {
  const double h = duration / steps;
  auto axpy = [](const AcrobotState& a, double k, const AcrobotState& d) {
    return AcrobotState{a.theta1 + k * d.theta1, a.theta2 + k * d.theta2, a.dtheta1 + k * d.dtheta1,
                        a.dtheta2 + k * d.dtheta2};
  };
  for (int i = 0; i < steps; ++i) {
    const AcrobotState k1 = acrobot_derivative(p, s, torque);
    const AcrobotState k2 = acrobot_derivative(p, axpy(s, h / 2, k1), torque);
    const AcrobotState k3 = acrobot_derivative(p, axpy(s, h / 2, k2), torque);
    const AcrobotState k4 = acrobot_derivative(p, axpy(s, h, k3), torque);
    s.theta1 += h / 6 * (k1.theta1 + 2 * k2.theta1 + 2 * k3.theta1 + k4.theta1);
    s.theta2 += h / 6 * (k1.theta2 + 2 * k2.theta2 + 2 * k3.theta2 + k4.theta2);
    s.dtheta1 += h / 6 * (k1.dtheta1 + 2 * k2.dtheta1 + 2 * k3.dtheta1 + k4.dtheta1);
    s.dtheta2 += h / 6 * (k1.dtheta2 + 2 * k2.dtheta2 + 2 * k3.dtheta2 + k4.dtheta2);
  }
  return s;
}

/// The converged reference control step: 400 RK4 steps of 0.5 ms (against 800: below 1e-11 rad
/// and rad/s over the one-step states, measured 6.2e-12), then Gymnasium's wrap and clip.
AcrobotState acrobot_exact(const AcrobotParams& p, const AcrobotState& s, double torque) {
  AcrobotState n = acrobot_fine(p, s, torque, p.dt, 400);
  n.theta1 = wrap_angle(n.theta1, -kPi, kPi);
  n.theta2 = wrap_angle(n.theta2, -kPi, kPi);
  n.dtheta1 = bound(n.dtheta1, -p.max_vel_1, p.max_vel_1);
  n.dtheta2 = bound(n.dtheta2, -p.max_vel_2, p.max_vel_2);
  return n;
}

BulletAcrobotParams bullet_acrobot_params(int substeps = -1) {
  BulletAcrobotParams p;
  if (substeps > 0) p.substeps = substeps;
  return p;
}

/// The acrobot's training states: `random` draws of acrobot_sample_state (seeded) and, where the
/// worst errors of both integrators lie, the rate corners (+-pi, +-2 pi rad/s) on a 12 x 12 grid
/// of angles; every state with a seeded action.
std::vector<std::pair<State, int>> acrobot_one_step_states(int random, bool corners) {
  const AcrobotParams p;
  std::vector<std::pair<State, int>> out;
  Rng rng(7);
  for (int i = 0; i < random; ++i) {
    State s;
    AcrobotRules::sample_state(p, rng, s);
    out.push_back({s, rng.uniform_int(3)});
  }
  if (corners)
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j)
        for (double w1 : {-p.sample_rate_1_range, p.sample_rate_1_range})
          for (double w2 : {-p.sample_rate_2_range, p.sample_rate_2_range})
            out.push_back({State{-kPi + 2 * kPi * i / 12, -kPi + 2 * kPi * j / 12, w1, w2}, rng.uniform_int(3)});
  return out;
}

/// Worst one-step deviation from the exact motion for Bullet at `substeps` (or, with substeps = 0,
/// for Acrobot-v1's RK4 step), angles compared modulo whole turns.
Deviation acrobot_one_step(int substeps, int random, bool corners) {
  const AcrobotParams gym;
  BulletAcrobot sim(bullet_acrobot_params(std::max(substeps, 1)));
  Rng noise(1);
  Deviation d;
  double obs[6];
  for (const auto& [s, a] : acrobot_one_step_states(random, corners)) {
    const AcrobotState start = read_acrobot_state(s);
    const double torque = acrobot_torque(gym, a, noise);
    const State exact = acrobot_array(acrobot_exact(gym, start, torque));
    if (substeps == 0) {
      d.add(acrobot_array(acrobot_step(gym, start, torque)), exact, true);
    } else {
      sim.set_state(s);
      sim.step(a, obs);
      d.add(get_state(sim), exact, true);
    }
  }
  return d;
}

// The requirement that sets the default substeps, the cart-pole's: Bullet's worst one-step
// deviation from the exact motion over the training states stays below Acrobot-v1's own (its single
// RK4 step of 0.2 s against the same exact motion), component by component. RK4's error is fourth
// order in dt but dt is large and the rates reach 2 pi rad/s, so the worst states are the rate
// corners (2000 random states alone understate both maxima by up to 30%; the 12 x 12 corner grid
// reproduces the maxima of a 48 x 48 one and 20000 random states to 1%). Measured over these 2576
// states, Bullet at the default 35 substeps (h = 5.7 ms) / Acrobot-v1: theta1 1.59e-2 / 2.28e-2 rad,
// theta2 2.19e-2 / 3.78e-2 rad, dtheta1 8.65e-2 / 8.92e-2 rad/s (the binding component, 3% margin),
// dtheta2 0.102 / 0.185 rad/s; 34 substeps give 8.93e-2 in dtheta1, not below. The requirement is
// the bound.
TEST(BulletAcrobotParity, OneStepErrorIsBelowAcrobotV1s) {
  const int n = BulletAcrobotParams{}.substeps;
  const Deviation gym = acrobot_one_step(0, 2000, true);
  const Deviation d = acrobot_one_step(n, 2000, true);
  std::printf("[ parity ] acrobot one-step vs exact (%d states): Acrobot-v1 %s | bullet %d substeps %s\n", d.compared,
              text(gym).c_str(), n, text(d).c_str());
  EXPECT_EQ(n, 35);
  for (size_t k = 0; k < 4; ++k) EXPECT_LT(d.worst[k], gym.worst[k]) << k;
}

// First order: doubling the substeps halves the one-step error. Measured ratios e(n) / e(2n) for
// n = 35, 70, 140 over 300 random training states and the four components: 1.998-2.004,
// 1.999-2.002, 2.000-2.001; bound [1.8, 2.2].
TEST(BulletAcrobotParity, ErrorIsFirstOrderInTheSubstep) {
  Deviation previous = acrobot_one_step(35, 300, false);
  for (int substeps : {70, 140, 280}) {
    const Deviation d = acrobot_one_step(substeps, 300, false);
    std::printf("[ parity ] bullet acrobot substeps %d -> %d: error ratio %.3f..%.3f\n", substeps / 2, substeps,
                previous.ratio_min(d), previous.ratio_max(d));
    EXPECT_GT(previous.ratio_min(d), 1.8) << substeps;
    EXPECT_LT(previous.ratio_max(d), 2.2) << substeps;
    previous = d;
  }
}

/// Action sequences of 10 steps (2 s): constant +, constant -, alternating pairs, seeded random,
/// and the energy-pumping rule a = (dtheta1 > 0 ? + : -) run on the exact model and recorded.
std::vector<std::vector<int>> acrobot_sequences(const State& start) {
  const AcrobotParams p;
  std::vector<std::vector<int>> s;
  s.push_back(std::vector<int>(10, 2));
  s.push_back(std::vector<int>(10, 0));
  s.push_back({2, 2, 0, 0, 2, 2, 0, 0, 2, 2});
  Rng rng(5);
  std::vector<int> random, pump;
  for (int t = 0; t < 10; ++t) random.push_back(rng.uniform_int(3));
  s.push_back(random);
  AcrobotState r = read_acrobot_state(start);
  for (int t = 0; t < 10; ++t) {
    pump.push_back(r.dtheta1 > 0 ? 2 : 0);
    r = acrobot_exact(p, r, pump.back() - 1.0);
  }
  s.push_back(pump);
  return s;
}

/// Start states (theta1, theta2, dtheta1, dtheta2): Acrobot-v1 starts (inside U[-0.1, 0.1]) and three
/// swinging ones.
const std::vector<State> kAcrobotStarts = {
    {0, 0, 0, 0}, {0.05, -0.08, 0.1, -0.02}, {1.0, -0.5, 0.5, 1.0}, {-2.0, 1.0, -1.0, 2.0}, {2.5, 0.3, 0, -1.5}};

Deviation acrobot_tracking(int substeps, int& disagreements) {
  const AcrobotParams gym;
  BulletAcrobot sim(bullet_acrobot_params(std::max(substeps, 1)));
  Acrobot analytic(gym);
  Environment& env = substeps == 0 ? static_cast<Environment&>(analytic) : sim;
  const ReferenceStep exact = [&](const State& s, int a, bool& terminated) {
    const AcrobotState n = acrobot_exact(gym, read_acrobot_state(s), a - 1.0);
    terminated = acrobot_terminal(gym, n);
    return acrobot_array(n);
  };
  Deviation d;
  disagreements = 0;
  for (const State& start : kAcrobotStarts)
    for (const auto& actions : acrobot_sequences(start)) track(exact, env, start, actions, true, d, disagreements);
  return d;
}

// Open-loop tracking over 25 sequences of 2 s from 5 starts (200 of their 250 steps compared: the
// sequences that reach the goal are compared up to it, and reach it on the same step in all models). The swinging acrobot is chaotic, so one-step errors grow along a sequence; the result
// is still first order in the substep. Measured worst (theta1, theta2, dtheta1, dtheta2): default
// 35 substeps 1.78e-2, 4.32e-2 rad, 2.97e-2, 5.21e-2 rad/s; 70 substeps 8.9e-3, 2.16e-2, 1.49e-2,
// 2.60e-2 (ratios 2.00); 560 substeps 1.11e-3, 2.69e-3, 1.86e-3, 3.24e-3. Acrobot-v1's own single
// RK4 step: 1.29e-2, 2.35e-2, 2.36e-2, 3.44e-2 -- below Bullet's default along these sequences
// (about 70 substeps would be needed to be below it in every component). Bounds: ratio default ->
// 2x substeps in [1.8, 2.2]; at 560 substeps 10x the measured; terminations agree.
TEST(BulletAcrobotParity, TracksTheExactMotionOnActionSequences) {
  const int n = BulletAcrobotParams{}.substeps;
  int dis_gym = 0, dis_default = 0, dis_half = 0, dis_fine = 0;
  const Deviation gym = acrobot_tracking(0, dis_gym);
  const Deviation d = acrobot_tracking(n, dis_default);
  const Deviation half = acrobot_tracking(2 * n, dis_half);
  const Deviation fine = acrobot_tracking(16 * n, dis_fine);
  std::printf("[ parity ] acrobot 2 s sequences (%d steps) vs exact: Acrobot-v1 %s | bullet default %s | 2x substeps "
              "%s | 16x %s; termination disagreements %d %d %d %d\n",
              d.compared, text(gym).c_str(), text(d).c_str(), text(half).c_str(), text(fine).c_str(), dis_gym,
              dis_default, dis_half, dis_fine);
  EXPECT_GT(d.compared, 150);
  EXPECT_GT(d.ratio_min(half), 1.8);
  EXPECT_LT(d.ratio_max(half), 2.2);
  const State fine_bound{1e-2, 3e-2, 2e-2, 3e-2};  // 10x the measured figures
  for (size_t k = 0; k < 4; ++k) EXPECT_LT(fine.worst[k], fine_bound[k]) << k;
  EXPECT_EQ(dis_default, 0);
  EXPECT_EQ(dis_fine, 0);
}

// Sign conventions: theta1 = 0 hangs straight down (a link displaced to +theta1 at rest swings back:
// gravity restores it); the inverted position theta1 = pi is unstable; a positive torque on joint 2
// from rest turns the second link toward +theta2 and, by reaction, the first toward -theta1 (from
// the equations at rest hanging down: th2'' = tau / (d22 - d2^2 / d1) > 0, th1'' = -d2 th2'' / d1 < 0).
TEST(BulletAcrobot, SignConventions) {
  BulletAcrobot env;
  double obs[6], s[4];
  env.set_state(State{0, 0, 0, 0});
  const StepResult r = env.step(2, obs);
  EXPECT_EQ(r.applied_input, 1.0);
  env.get_state(s);
  EXPECT_LT(s[0], 0.0);
  EXPECT_GT(s[1], 0.0);
  EXPECT_LT(s[2], 0.0);
  EXPECT_GT(s[3], 0.0);
  env.set_state(State{0, 0, 0, 0});
  env.step(0, obs);
  env.get_state(s);
  EXPECT_GT(s[0], 0.0);
  EXPECT_LT(s[1], 0.0);
  env.set_state(State{0.3, 0, 0, 0});
  env.step(1, obs);
  env.get_state(s);
  EXPECT_LT(s[0], 0.3);
  EXPECT_LT(s[2], 0.0);
  env.set_state(State{kPi - 0.05, 0, 0, 0});  // nearly inverted, leaning toward +theta1 of the top
  env.step(1, obs);
  env.get_state(s);
  EXPECT_LT(s[2], 0.0);  // falls away from the top toward smaller theta1
}

/// Worst energy error (J) over 10 s with zero torque from `start`, and how many wraps were applied.
double acrobot_free_swing(int substeps, const State& start, int& wraps) {
  const AcrobotParams p;
  BulletAcrobot env(bullet_acrobot_params(substeps));
  env.set_state(start);
  const double e0 = acrobot_energy(p, read_acrobot_state(start));
  double worst = 0;
  double obs[6];
  State previous = start, s;
  wraps = 0;
  for (int t = 0; t < 50; ++t) {
    env.step(1, obs);
    env.get_state(s);
    for (size_t k = 0; k < 2; ++k) wraps += std::fabs(s[k] - previous[k]) > kPi;
    EXPECT_LT(std::fabs(s[2]), p.max_vel_1) << "the clip would remove energy";
    EXPECT_LT(std::fabs(s[3]), p.max_vel_2) << "the clip would remove energy";
    worst = std::max(worst, std::fabs(acrobot_energy(p, read_acrobot_state(s)) - e0));
    previous = s;
  }
  return worst;
}

// No damping: with zero torque the energy is a constant of the motion, and writing the wrapped
// angles back to Bullet (a whole turn) changes nothing. Semi-implicit Euler keeps the energy in an
// O(h) band without drift, so the error halves with the substep. Measured over 10 s (50 steps) at
// 35, 70, 140 substeps: from (1, -0.5, 0.5, 1), E0 = -10.2 J, 0.115, 5.8e-2, 2.9e-2 J; from
// (2, 1, 0, 5), E0 = 26.6 J, the second link turning over (9 wraps written back), 0.52, 0.24, 0.12 J.
// Bounds: ratios e(n) / e(2n) in [1.7, 2.3] (measured 1.99, 1.99; 2.18, 1.99); the default's band
// below 10x the measured (1 J, 5 J); the wrap exercised.
TEST(BulletAcrobot, ConservesEnergyWithoutTorque) {
  const std::array<std::pair<State, double>, 2> cases{{{State{1.0, -0.5, 0.5, 1.0}, 1.0}, {State{2.0, 1.0, 0, 5.0}, 5.0}}};
  for (const auto& [start, band] : cases) {
    int w35 = 0, w70 = 0, w140 = 0;
    const double e35 = acrobot_free_swing(35, start, w35);
    const double e70 = acrobot_free_swing(70, start, w70);
    const double e140 = acrobot_free_swing(140, start, w140);
    std::printf("[ parity ] bullet acrobot free swing 10 s from (%g, %g, %g, %g), E0 %.3f J: energy error %.3e %.3e "
                "%.3e J at 35, 70, 140 substeps; %d wraps\n",
                start[0], start[1], start[2], start[3], acrobot_energy(AcrobotParams{}, read_acrobot_state(start)),
                e35, e70, e140, w35);
    EXPECT_LT(e35, band);
    EXPECT_GT(e35 / e70, 1.7);
    EXPECT_LT(e35 / e70, 2.3);
    EXPECT_GT(e70 / e140, 1.7);
    EXPECT_LT(e70 / e140, 2.3);
    if (start[3] == 5.0) {
      EXPECT_GT(w35, 0) << "the second link turns over";
    }
  }
}

// Gymnasium's post-step map: angles in [-pi, pi] and rates within the bounds after every step, over
// training states and states with rates anywhere up to the bounds; terminal exactly when the
// analytic test says so, with reward 0 then and -1 otherwise.
TEST(BulletAcrobot, WrapsClipsAndFollowsTheAnalyticRules) {
  BulletAcrobot env;
  const AcrobotParams& p = env.params();
  double obs[6], s[4];
  Rng rng(3);
  int terminals = 0, wrapped = 0;
  for (int i = 0; i < 1000; ++i) {
    State st;
    env.sample_state(rng, st);
    if (i % 2 == 1) {  // every other state with rates anywhere in the bounds
      st[2] = rng.uniform(-p.max_vel_1, p.max_vel_1);
      st[3] = rng.uniform(-p.max_vel_2, p.max_vel_2);
    }
    env.set_state(st);
    const StepResult r = env.step(rng.uniform_int(3), obs);
    env.get_state(s);
    EXPECT_GE(s[0], -kPi);
    EXPECT_LE(s[0], kPi);
    EXPECT_GE(s[1], -kPi);
    EXPECT_LE(s[1], kPi);
    EXPECT_LE(std::fabs(s[2]), p.max_vel_1);
    EXPECT_LE(std::fabs(s[3]), p.max_vel_2);
    wrapped += std::fabs(s[0] - st[0]) > kPi || std::fabs(s[1] - st[1]) > kPi;
    EXPECT_EQ(r.terminated, acrobot_terminal(p, read_acrobot_state(s)));
    EXPECT_EQ(r.reward, r.terminated ? 0.0 : -1.0);
    terminals += r.terminated;
  }
  std::printf("[ parity ] bullet acrobot post-step map: %d steps wrapped, %d terminal of 1000\n", wrapped, terminals);
  EXPECT_GT(wrapped, 100);
  EXPECT_GT(terminals, 10);  // the training box covers the goal region
}

// The clip is exact and Bullet continues from exactly the reported state: with the rate bounds
// lowered to 0.5 rad/s, the first link released at rest from theta1 = 1 rad reaches -1.02 rad/s in
// the exact motion within 0.2 s (Bullet's one-step rate error there: 3.5e-5 rad/s), so
// Bullet's reported rate is exactly -0.5; and the steps
// after a clip and after a wrap are bit for bit those of a fresh instance set to the reported state
// (the wrapped and clipped coordinates were written back).
TEST(BulletAcrobot, ClipsExactlyAndContinuesFromTheReportedState) {
  BulletAcrobotParams slow;
  slow.max_vel_1 = slow.max_vel_2 = 0.5;
  slow.sample_rate_1_range = slow.sample_rate_2_range = 0.5;
  BulletAcrobot env(slow), fresh(slow);
  double obs[6], again[6], s[4];
  env.set_state(State{1.0, 0, 0, 0});
  env.step(1, obs);
  env.get_state(s);
  EXPECT_EQ(s[2], -0.5);
  EXPECT_LT(acrobot_fine(slow, {1.0, 0, 0, 0}, 0, slow.dt, 400).dtheta1, -0.9);
  fresh.set_state(s);
  env.step(2, obs);
  fresh.step(2, again);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(obs[k], again[k]) << "after a clip, component " << k;

  BulletAcrobot fast, fresh_fast;
  fast.set_state(State{kPi - 0.1, 0, 2.0, 0});  // crosses theta1 = pi within the step
  fast.step(1, obs);
  fast.get_state(s);
  EXPECT_LT(s[0], 0.0) << "wrapped from above pi";
  fresh_fast.set_state(s);
  fast.step(1, obs);
  fresh_fast.step(1, again);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(obs[k], again[k]) << "after a wrap, component " << k;
}

// set_state writes the joint positions and velocities exactly and get_state reads them back bit for
// bit; the observation is Gymnasium's; a repeated set_state + step reproduces the step bit for bit.
TEST(BulletAcrobot, SetStateRoundTrip) {
  BulletAcrobot env;
  Rng rng(11);
  double obs[6], again[6];
  for (int i = 0; i < 200; ++i) {
    State s;
    env.sample_state(rng, s);
    env.set_state(s);
    EXPECT_EQ(get_state(env), s);
    env.observe(obs);
    EXPECT_EQ(obs[0], std::cos(s[0]));
    EXPECT_EQ(obs[1], std::sin(s[0]));
    EXPECT_EQ(obs[2], std::cos(s[1]));
    EXPECT_EQ(obs[3], std::sin(s[1]));
    EXPECT_EQ(obs[4], s[2]);
    EXPECT_EQ(obs[5], s[3]);
    const int a = rng.uniform_int(3);
    env.step(a, obs);
    env.set_state(s);
    env.step(a, again);
    for (int k = 0; k < 6; ++k) EXPECT_EQ(obs[k], again[k]);
  }
  EXPECT_EQ(env.spec().id, "acrobot");
  EXPECT_EQ(env.spec().backend, "bullet");
  EXPECT_EQ(env.spec().num_actions(), 3);
}

TEST(BulletAcrobot, ListsTheAnalyticParametersPlusSubsteps) {
  ParamList analytic, bullet;
  AcrobotParams a;
  BulletAcrobotParams b;
  a.bind(analytic);
  b.bind(bullet);
  for (const auto& s : analytic.specs()) EXPECT_TRUE(bullet.has(s.name)) << s.name;
  EXPECT_TRUE(bullet.has("substeps"));
  EXPECT_EQ(bullet.specs().size(), analytic.specs().size() + 1);
  b.dynamics = AcrobotDynamics::kNips;
  EXPECT_THROW(BulletAcrobot{b}, InputError);
}

}  // namespace
}  // namespace cipg
