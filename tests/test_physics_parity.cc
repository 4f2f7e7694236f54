// Parity of the physics backends with the analytic models they reproduce: the Bullet cart-pole
// against eq. 31 (RK4, accurate to 1e-7 rad here), the Box2D car against eq. 33, on fixed action
// sequences from several start states with the noise off.
//
// Tolerance rule (docs/physics.md): measure the residual, set the tolerance about 10x above it, one
// significant digit; each tolerance states both. The residuals are deterministic (fixed seeds,
// fixed sequences), so a tolerance only trips when the physics changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "envs/box2d/mountain_car.h"
#include "envs/bullet/pendulum.h"
#include "envs/mountain_car/mountain_car.h"
#include "envs/pendulum/pendulum.h"
#include "envs/registry.h"
#include "tests/alloc_counter.h"

namespace cipg {
namespace {

constexpr double kPi = 3.141592653589793;

// ------------------------------------------------------------------------------------------------
// Bullet cart-pole
// ------------------------------------------------------------------------------------------------

/// The analytic reference: RK4 with 64 substeps (one-step error below 1e-9 rad), noise off.
std::unique_ptr<Environment> reference_pendulum() {
  return make_environment("pendulum", "analytic", {{"noise_amplitude", "0"}, {"substeps", "64"}});
}

std::unique_ptr<Environment> bullet_pendulum(int substeps = -1, std::string formulation = "multibody") {
  ParamMap p{{"noise_amplitude", "0"}, {"formulation", formulation}};
  if (substeps > 0) p["substeps"] = std::to_string(substeps);
  return make_environment("pendulum", "bullet", p);
}

struct Deviation {
  double first = 0, second = 0;  ///< largest |difference| of the two observation components
  int compared = 0;              ///< steps compared (both models in a non-terminal state)
  int exact_terminations = 0;    ///< sequences that terminated on the same step in both models (or in neither)
  int band_terminations = 0;     ///< sequences whose termination steps differ by exactly one
  int other_terminations = 0;    ///< any other disagreement (a failure of parity)
};

/// Runs `actions` from `start` in both environments and compares the observations of every step that
/// leaves both in a non-terminal state (a terminal state's observation is never used: the critic's
/// next features are 0 there). When one model terminates first, the other takes one more step (the
/// last action again if the sequence is over) to tell a one-step band from a disagreement.
void compare(Environment& ref, Environment& sim, std::span<const double> start, const std::vector<int>& actions,
             Deviation& d) {
  ref.set_state(start);
  sim.set_state(start);
  double a[2], b[2];
  int ref_end = -1, sim_end = -1;
  const int n = static_cast<int>(actions.size());
  for (int t = 0; t < n && ref_end < 0 && sim_end < 0; ++t) {
    const bool ta = ref.step(actions[t], a).terminated;
    const bool tb = sim.step(actions[t], b).terminated;
    if (ta) ref_end = t;
    if (tb) sim_end = t;
    if (!ta && !tb) {
      d.first = std::max(d.first, std::fabs(a[0] - b[0]));
      d.second = std::max(d.second, std::fabs(a[1] - b[1]));
      ++d.compared;
    }
  }
  // one more step for the survivor
  const int last = ref_end >= 0 ? ref_end : sim_end;
  if (last >= 0 && (ref_end < 0 || sim_end < 0)) {
    const int action = actions[static_cast<size_t>(std::min(last + 1, n - 1))];
    if (ref_end < 0 && ref.step(action, a).terminated) ref_end = last + 1;
    if (sim_end < 0 && sim.step(action, b).terminated) sim_end = last + 1;
  }
  if (ref_end == sim_end) {
    ++d.exact_terminations;
  } else if (ref_end >= 0 && sim_end >= 0) {
    ++d.band_terminations;  // they differ by exactly one by construction
  } else {
    ++d.other_terminations;
  }
}

/// Five 10-step sequences (1 s) from `start`: alternating pushes, no force, constant push, seeded
/// random, and the bang-bang balancing rule a = (theta + 0.3 theta_dot > 0 ? push right : push left)
/// run on the analytic model and recorded (then replayed open loop on both models).
std::vector<std::vector<int>> pendulum_sequences(std::span<const double> start) {
  std::vector<std::vector<int>> s;
  s.push_back({2, 2, 2, 0, 0, 0, 2, 2, 2, 0});
  s.push_back(std::vector<int>(10, 1));
  s.push_back(std::vector<int>(10, 2));
  Rng rng(5);
  std::vector<int> random;
  for (int i = 0; i < 10; ++i) random.push_back(rng.uniform_int(3));
  s.push_back(random);
  auto ref = reference_pendulum();
  ref->set_state(start);
  double obs[2] = {start[0], start[1]};
  std::vector<int> balance;
  for (int i = 0; i < 10; ++i) {
    balance.push_back(obs[0] + 0.3 * obs[1] > 0 ? 2 : 0);
    if (ref->step(balance.back(), obs).terminated) break;
  }
  balance.resize(10, 1);
  s.push_back(balance);
  return s;
}

/// Start states (theta, theta_dot, x, x_dot) inside the training box, one moving cart among them.
const std::vector<std::array<double, 4>> kPendulumStarts = {
    {0.1, 0, 0, 0}, {-0.3, 1.0, 0, 0}, {0.05, -0.5, 0.2, 0.3}, {1.0, -2.0, 0, 0}, {-0.8, 0.5, 0, 0}};

Deviation pendulum_parity(int substeps, const std::string& formulation) {
  auto ref = reference_pendulum();
  auto sim = bullet_pendulum(substeps, formulation);
  Deviation d;
  for (const auto& start : kPendulumStarts)
    for (const auto& actions : pendulum_sequences(start)) compare(*ref, *sim, start, actions, d);
  return d;
}

/// Largest one-step deviation over `n` training states and random actions (seeded).
Deviation pendulum_one_step(int substeps, const std::string& formulation, int n) {
  auto ref = reference_pendulum();
  auto sim = bullet_pendulum(substeps, formulation);
  Rng rng(7);
  double s[4], a[2], b[2];
  Deviation d;
  for (int i = 0; i < n; ++i) {
    ref->sample_state(rng, s);
    const int action = rng.uniform_int(3);
    ref->set_state(s);
    sim->set_state(s);
    ref->step(action, a);
    sim->step(action, b);
    d.first = std::max(d.first, std::fabs(a[0] - b[0]));
    d.second = std::max(d.second, std::fabs(a[1] - b[1]));
    ++d.compared;
  }
  return d;
}

// The default substep count is chosen by this requirement: Bullet's worst one-step deviation from
// eq. 31 over the training distribution stays inside the band that the paper's own force noise
// (U[-10, 10] N) spreads one step over at upright, so the engine's error is no larger than noise
// the task already has. The band is computed from the analytic model: 8.95e-3 rad, 0.182 rad/s.
// Measured at 10 substeps (2000 states): 8.6e-3 rad, 2.0e-2 rad/s (multibody); 8.8e-3 rad,
// 2.2e-2 rad/s (rigid_body). 9 substeps give 9.6e-3 rad, outside the band. This is a requirement
// with a 4% margin, not a residual tolerance.
TEST(BulletPendulumParity, OneStepErrorStaysInsideTheNoiseBand) {
  PendulumParams p;
  const CartPoleState up{0, 0, 0, 0};
  const CartPoleState pushed = cartpole_integrate(p, up, p.noise_amplitude, p.dt, 64);
  const CartPoleState free = cartpole_integrate(p, up, 0.0, p.dt, 64);
  const double band_theta = std::fabs(pushed.theta - free.theta);
  const double band_rate = std::fabs(pushed.theta_dot - free.theta_dot);
  EXPECT_NEAR(band_theta, 8.95e-3, 1e-5);
  for (const char* formulation : {"multibody", "rigid_body"}) {
    const Deviation d = pendulum_one_step(-1, formulation, 2000);
    EXPECT_LT(d.first, band_theta) << formulation;
    EXPECT_LT(d.second, band_rate) << formulation;
    std::printf("[ parity ] bullet %s one-step: theta %.3e rad, rate %.3e rad/s (band %.3e, %.3e)\n", formulation,
                d.first, d.second, band_theta, band_rate);
  }
}

// Open-loop tracking over 1 s sequences (25 sequences from 5 starts, non-terminal steps only).
// Derivation: semi-implicit Euler injects about tau h |theta_dd| / 2 per step into the angle
// (h = dt / substeps; at most 8.6e-3 rad at 10 substeps, above) and the unstable pole amplifies it
// by up to e^(4.16/s t) (upright growth rate sqrt(g / (l (4/3 - m/(m+M))))) until a sequence fails.
// Measured residual at the default 10 substeps: 0.19 rad and 0.68 rad/s -- 10x of that says nothing
// about a pole that fails at 1.57 rad. The residual is first order in the substep (ratio to 20
// substeps measured 1.99 and 2.00, checked in [1.8, 2.2]), so tracking is checked tightly at 160
// substeps (h = 0.625 ms): measured 1.2e-2 rad and 4.3e-2 rad/s, tolerances 0.1 rad and 0.4 rad/s.
// Terminations at the default: the failure step agrees in 21 sequences and differs by one (a pole
// within a step of pi/2) in 4; any larger disagreement fails the test.
TEST(BulletPendulumParity, TracksTheAnalyticPendulumOnActionSequences) {
  const Deviation d = pendulum_parity(-1, "multibody");
  const Deviation half = pendulum_parity(20, "multibody");
  const Deviation fine = pendulum_parity(160, "multibody");
  std::printf("[ parity ] bullet multibody 1 s sequences (%d steps): theta %.3e rad, rate %.3e rad/s; "
              "terminations exact %d, one-step band %d; at 20 substeps %.3e, %.3e; at 160 %.3e, %.3e\n",
              d.compared, d.first, d.second, d.exact_terminations, d.band_terminations, half.first, half.second,
              fine.first, fine.second);
  EXPECT_LT(fine.first, 0.1);
  EXPECT_LT(fine.second, 0.4);
  EXPECT_GT(d.first / half.first, 1.8);
  EXPECT_LT(d.first / half.first, 2.2);
  EXPECT_GT(d.second / half.second, 1.8);
  EXPECT_LT(d.second / half.second, 2.2);
  for (const Deviation* x : {&d, &half, &fine}) {
    EXPECT_EQ(x->other_terminations, 0);
    EXPECT_EQ(x->exact_terminations + x->band_terminations, 25);
  }
}

// Semi-implicit Euler is first order: doubling the substeps halves the one-step error. Observed
// ratios e(n) / e(2n) for n = 10, 20, 40, 80: 2.00, 2.00, 2.00 in the angle and in the rate
// (order log2 = 1.00); the band [1.8, 2.2] is a first-order integrator and nothing else (second
// order would give 4, a constant error floor such as leftover damping would give ratios toward 1).
TEST(BulletPendulumParity, ErrorIsFirstOrderInTheSubstep) {
  for (const char* formulation : {"multibody", "rigid_body"}) {
    double previous_theta = 0, previous_rate = 0;
    for (int substeps : {10, 20, 40, 80}) {
      const Deviation d = pendulum_one_step(substeps, formulation, 200);
      if (previous_theta > 0) {
        const double ratio_theta = previous_theta / d.first, ratio_rate = previous_rate / d.second;
        std::printf("[ parity ] bullet %s substeps %d -> %d: error ratio theta %.3f, rate %.3f\n", formulation,
                    substeps / 2, substeps, ratio_theta, ratio_rate);
        EXPECT_GT(ratio_theta, 1.8) << formulation << " " << substeps;
        EXPECT_LT(ratio_theta, 2.2) << formulation << " " << substeps;
        EXPECT_GT(ratio_rate, 1.8) << formulation << " " << substeps;
        EXPECT_LT(ratio_rate, 2.2) << formulation << " " << substeps;
      }
      previous_theta = d.first;
      previous_rate = d.second;
    }
  }
}

// Sign conventions from eq. 31 (theta_dd has -a cos(th) F): a push toward +x moves the cart to +x
// and tips the upright pole toward -x; a pole leaning toward +x falls further toward +x.
TEST(BulletPendulum, SignConventionsFollowEquation31) {
  auto env = bullet_pendulum();
  double obs[2], state[4];
  const double upright[4] = {0, 0, 0, 0};
  env->set_state(upright);
  env->step(2, obs);  // +50 N
  env->get_state(state);
  EXPECT_LT(state[0], 0.0);
  EXPECT_LT(state[1], 0.0);
  EXPECT_GT(state[2], 0.0);
  EXPECT_GT(state[3], 0.0);
  const double leaning[4] = {0.2, 0, 0, 0};
  env->set_state(leaning);
  env->step(1, obs);
  EXPECT_GT(obs[0], 0.2);
  EXPECT_GT(obs[1], 0.0);
}

// No damping, no friction: with F = 0 the cart-pole's energy (J) and horizontal momentum (kg m/s)
// are constants of the motion. Over 10 s of free swinging (failure disabled) Bullet's semi-implicit
// Euler keeps both within a first-order band that halves with the substep (no secular drift):
// measured at 10, 20, 40 substeps: energy 0.74, 0.38, 0.19 J (of 5.5 J, swinging through -9.8 J at
// the bottom); momentum 0.43, 0.21, 0.11 kg m/s.
// The tolerance is on that first-order behaviour: ratios e(n) / e(2n) in [1.7, 2.3] (measured 1.93,
// 2.02 for the energy, 2.00, 2.00 for the momentum). With Bullet's default multibody damping of
// 0.04 left on, the energy error is 11 J at every substep count (the pole comes to rest hanging
// down) and the ratios are 1.0; this test, and the three above, fail.
std::pair<double, double> free_swing_drift(int substeps) {
  PendulumParams p;
  auto env = make_environment("pendulum", "bullet",
                              {{"noise_amplitude", "0"}, {"failure_angle", "3.2"}, {"max_episode_steps", "1000000"},
                               {"substeps", std::to_string(substeps)}});
  const CartPoleState start{1.0, 0.5, 0.1, -0.2};
  const double s0[4] = {start.theta, start.theta_dot, start.x, start.x_dot};
  env->set_state(s0);
  const double e0 = cartpole_energy(p, start), m0 = cartpole_momentum(p, start);
  double obs[2], st[4], worst_e = 0, worst_m = 0;
  for (int t = 0; t < 100; ++t) {
    env->step(1, obs);
    env->get_state(st);
    const CartPoleState s{st[0], st[1], st[2], st[3]};
    worst_e = std::max(worst_e, std::fabs(cartpole_energy(p, s) - e0));
    worst_m = std::max(worst_m, std::fabs(cartpole_momentum(p, s) - m0));
  }
  return {worst_e, worst_m};
}

TEST(BulletPendulum, ConservesEnergyAndMomentumWithoutForce) {
  const auto [e10, m10] = free_swing_drift(10);
  const auto [e20, m20] = free_swing_drift(20);
  const auto [e40, m40] = free_swing_drift(40);
  std::printf("[ parity ] bullet free swing 10 s: energy %.3e %.3e %.3e J, momentum %.3e %.3e %.3e kg m/s\n", e10, e20,
              e40, m10, m20, m40);
  for (double ratio : {e10 / e20, e20 / e40, m10 / m20, m20 / m40}) {
    EXPECT_GT(ratio, 1.7);
    EXPECT_LT(ratio, 2.3);
  }
}

TEST(BulletPendulum, ListsTheAnalyticParametersPlusBullets) {
  const auto specs = find_environment("pendulum", "bullet").params();
  std::vector<std::string> names;
  for (const auto& s : specs) names.push_back(s.name);
  for (const auto& s : find_environment("pendulum", "analytic").params())
    EXPECT_NE(std::find(names.begin(), names.end(), s.name), names.end()) << s.name;
  EXPECT_NE(std::find(names.begin(), names.end(), "formulation"), names.end());
  EXPECT_THROW(make_environment("pendulum", "bullet", {{"formulation", "featherstone"}}), InputError);
}

// ------------------------------------------------------------------------------------------------
// Box2D mountain car
// ------------------------------------------------------------------------------------------------

/// Eight sequences of up to 160 steps: forward, coast, reverse, 20/20 bang-bang, four seeded random.
std::vector<std::vector<int>> car_sequences() {
  std::vector<std::vector<int>> s;
  s.push_back(std::vector<int>(150, 2));
  s.push_back(std::vector<int>(150, 1));
  s.push_back(std::vector<int>(150, 0));
  std::vector<int> bang;
  for (int k = 0; k < 4; ++k) {
    bang.insert(bang.end(), 20, 0);
    bang.insert(bang.end(), 20, 2);
  }
  s.push_back(bang);
  for (uint64_t seed = 5; seed < 9; ++seed) {
    Rng rng(seed);
    std::vector<int> random;
    for (int i = 0; i < 150; ++i) random.push_back(rng.uniform_int(3));
    s.push_back(random);
  }
  return s;
}

const std::vector<std::array<double, 2>> kCarStarts = {{-0.5, 0},     {-0.9, 0.03}, {0.0, -0.04}, {-1.1, -0.02},
                                                       {0.3, 0.05},   {-0.7, 0.02}, {-0.2, 0.0}};

/// True when eq. 33 reaches the wall on `actions` from `start` before the goal.
bool touches_wall(std::span<const double> start, const std::vector<int>& actions) {
  MountainCar car;
  car.set_state(start);
  double obs[2];
  for (int a : actions) {
    const StepResult r = car.step(a, obs);
    if (obs[0] == car.params().min_position) return true;
    if (r.terminated) return false;
  }
  return false;
}

/// Parity over the sequences that stay off the wall (wall = false) or those that hit it (wall = true).
Deviation car_parity(const ParamMap& box2d_params, bool wall, int* sequences = nullptr) {
  Deviation d;
  int n = 0;
  for (const auto& start : kCarStarts) {
    for (const auto& actions : car_sequences()) {
      if (touches_wall(start, actions) != wall) continue;
      auto ref = make_environment("mountain_car", "analytic");
      auto sim = make_environment("mountain_car", "box2d", box2d_params);
      compare(*ref, *sim, start, actions, d);
      ++n;
    }
  }
  if (sequences) *sequences = n;
  return d;
}

/// The exact continuous-time model that Box2D approximates and eq. 33 discretises, in model units
/// and steps: a frictionless bead on h(x) = A sin(f x) under gravity g = gravity_term / (A f), with
/// eq. 33's timing (the engine's 0.001 a as a kick at the step's start, v reported as the
/// displacement per step). `full` keeps the slope factor and curvature term, otherwise the
/// small-slope limit x_dd = -gravity_term cos(f x). RK4 with 200 substeps per step.
class Bead {
 public:
  Bead(double amplitude, bool full) : A_(amplitude), g_(0.0025 / (amplitude * 3)), full_(full) {}

  void set(double x, double v) {
    x_ = x;
    u_ = v + 0.5 * accel(x, v);  // the displacement over a step is the velocity half a step back
  }
  /// One step under thrust a in {-1, 0, 1}; writes (x, displacement).
  void step(double a, double out[2]) {
    const double x0 = x_;
    u_ += 0.001 * a;
    const double h = 1.0 / 200;
    for (int i = 0; i < 200; ++i) {
      const double k1x = u_, k1u = accel(x_, u_);
      const double k2x = u_ + h / 2 * k1u, k2u = accel(x_ + h / 2 * k1x, k2x);
      const double k3x = u_ + h / 2 * k2u, k3u = accel(x_ + h / 2 * k2x, k3x);
      const double k4x = u_ + h * k3u, k4u = accel(x_ + h * k3x, k4x);
      x_ += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      u_ += h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    }
    out[0] = x_;
    out[1] = x_ - x0;
  }

 private:
  double accel(double x, double u) const {
    const double slope = A_ * 3 * std::cos(3 * x), curvature = -A_ * 9 * std::sin(3 * x);
    if (!full_) return -g_ * slope;
    return -(g_ * slope + slope * curvature * u * u) / (1 + slope * slope);
  }
  double A_, g_;
  bool full_;
  double x_ = 0, u_ = 0;
};

/// The three terms of the Box2D car's error budget over the 43 sequences off the wall (max over all
/// steps before the goal step; x in units, v in units/step).
struct CarBudget {
  Deviation discretisation;  ///< eq. 33 vs the exact small-slope ODE (time discretisation only)
  Deviation model_form;      ///< eq. 33 vs the exact bead (slope factor and curvature term added)
  Deviation engine;          ///< Box2D vs the exact bead on its hill (contact, hill shape, substeps, float)
};

CarBudget car_budget(const Box2DMountainCarParams& params) {
  CarBudget budget;
  for (const auto& start : kCarStarts) {
    for (const auto& actions : car_sequences()) {
      if (touches_wall(start, actions)) continue;
      MountainCar eq33;
      Box2DMountainCar box(params);
      Bead exact(params.hill_amplitude, true), small(params.hill_amplitude, false);
      eq33.set_state(start);
      box.set_state(start);
      exact.set(start[0], start[1]);
      small.set(start[0], start[1]);
      double e[2], b[2], x[2], s[2];
      for (int a : actions) {
        const bool eq33_done = eq33.step(a, e).terminated;
        const bool box_done = box.step(a, b).terminated;
        exact.step(a - 1.0, x);
        small.step(a - 1.0, s);
        if (eq33_done || box_done) break;
        for (int i = 0; i < 2; ++i) {
          double& d_disc = i == 0 ? budget.discretisation.first : budget.discretisation.second;
          double& d_form = i == 0 ? budget.model_form.first : budget.model_form.second;
          double& d_eng = i == 0 ? budget.engine.first : budget.engine.second;
          d_disc = std::max(d_disc, std::fabs(e[i] - s[i]));
          d_form = std::max(d_form, std::fabs(e[i] - x[i]));
          d_eng = std::max(d_eng, std::fabs(b[i] - x[i]));
        }
      }
    }
  }
  return budget;
}

void print_budget(const char* label, const CarBudget& b) {
  std::printf("[ parity ] box2d budget (%s): eq33-smallslope %.2e %.2e | eq33-bead %.2e %.2e | box2d-bead %.2e %.2e\n",
              label, b.discretisation.first, b.discretisation.second, b.model_form.first, b.model_form.second,
              b.engine.first, b.engine.second);
}

// Where the residual of the next test comes from, each term measured on its own:
//   eq. 33 vs the exact small-slope ODE (time discretisation only):        1.5e-3, 1.1e-4
//   eq. 33 vs the exact bead, slope factor and curvature term added:        2.4e-3, 1.7e-4
//   Box2D vs the exact bead (tangent hill, 2 substeps, contact, float):     5.3e-4, 3.6e-5
// Tolerances 2e-2 and 2e-3 on each, and the rule that set the defaults: Box2D's own error stays
// below the model-form gap between eq. 33 and the bead.
TEST(Box2DMountainCarParity, ErrorBudget) {
  const CarBudget b = car_budget({});
  print_budget("default", b);
  for (const Deviation* d : {&b.discretisation, &b.model_form, &b.engine}) {
    EXPECT_LT(d->first, 2e-2);
    EXPECT_LT(d->second, 2e-3);
  }
  EXPECT_LT(b.engine.first, b.model_form.first);
  EXPECT_LT(b.engine.second, b.model_form.second);
}

// Why 2 substeps: with the tangent hill Box2D's error against the exact bead does not depend on the
// substep (measured at 2 / 3 / 4 / 8 / 16 substeps: 5.3e-4, 4.9e-4, 5.0e-4, 5.3e-4, 5.2e-4 units;
// 3.6e-5, 2.8e-5, 2.8e-5, 2.9e-5, 2.9e-5 units/step): what remains is Box2D's contact slop and
// float rounding, not the integrator. The test asks that 8 substeps be no more than 1.5x better
// than the default in either component (measured ratios 1.00 and 1.26).
// The chain the tangent replaced (800 edges, piecewise-constant slope, 4 substeps: 2.1e-3,
// 1.3e-4) stays available as hill_shape = chain and must still meet the same rule.
TEST(Box2DMountainCarParity, TangentHillNeedsNoMoreSubsteps) {
  const CarBudget fine = car_budget([] {
    Box2DMountainCarParams p;
    p.substeps = 8;
    return p;
  }());
  const CarBudget coarse = car_budget({});
  const CarBudget chain = car_budget([] {
    Box2DMountainCarParams p;
    p.hill_shape = "chain";
    p.substeps = 4;
    return p;
  }());
  print_budget("tangent, 8 substeps", fine);
  print_budget("chain, 4 substeps", chain);
  EXPECT_LT(coarse.engine.first, 1.5 * fine.engine.first);
  EXPECT_LT(coarse.engine.second, 1.5 * fine.engine.second);
  EXPECT_LT(chain.engine.first, chain.model_form.first);
  EXPECT_LT(chain.engine.second, chain.model_form.second);
}

// Box2D against eq. 33 on the 43 start/sequence pairs that stay off the wall (up to 150 steps).
// Derived budget (docs/physics.md), each term measured on its own:
//   eq. 33 vs the exact small-slope ODE (eq. 33 is its leapfrog map, second order): 1.5e-3, 1.1e-4
//   + slope factor 1 + h'^2 and curvature term h' h'' x_d^2 at A = 0.005:          total 2.4e-3, 1.7e-4
//   Box2D vs the exact bead on its hill (tangent hill, contact, float, 2 substeps):  5.3e-4, 3.6e-5
// Measured residual Box2D vs eq. 33: 1.9e-3 (x, units) and 1.3e-4 (v, units/step); tolerances 2e-2
// and 1e-3 (with the 800-edge chain it was 2.8e-3 and 1.8e-4, tolerances 3e-2 and 2e-3). The goal is reached on the same step (or one step apart) in every sequence.
TEST(Box2DMountainCarParity, TracksEquation33OffTheWall) {
  int sequences = 0;
  const Deviation d = car_parity({}, false, &sequences);
  std::printf("[ parity ] box2d %d sequences off the wall (%d steps): x %.3e, v %.3e; goal exact %d, band %d\n",
              sequences, d.compared, d.first, d.second, d.exact_terminations, d.band_terminations);
  EXPECT_EQ(sequences, 43);
  EXPECT_LT(d.first, 2e-2);
  EXPECT_LT(d.second, 1e-3);
  EXPECT_EQ(d.other_terminations, 0);
}

// The first 10 steps of every sequence that stays off the wall in them, before the slow phase drift
// builds up: measured 2.3e-4 and 4.7e-5, tolerances 2e-3 and 5e-4 (chain: 2.9e-4 and 5.7e-5).
TEST(Box2DMountainCarParity, TracksEquation33StepByStepAtTheStart) {
  Deviation d;
  for (const auto& start : kCarStarts) {
    for (auto actions : car_sequences()) {
      actions.resize(10);
      if (touches_wall(start, actions)) continue;
      auto ref = make_environment("mountain_car", "analytic");
      auto sim = make_environment("mountain_car", "box2d");
      compare(*ref, *sim, start, actions, d);
    }
  }
  std::printf("[ parity ] box2d first 10 steps: x %.3e, v %.3e\n", d.first, d.second);
  EXPECT_LT(d.first, 2e-3);
  EXPECT_LT(d.second, 5e-4);
  EXPECT_EQ(d.other_terminations, 0);
}

// Eq. 33 is the small-slope limit: the slope terms shrink as A^2, so halving the hill's amplitude
// (and raising gravity to keep g A f) cuts the deviation about fourfold until the A-independent
// floor (eq. 33's time discretisation and Box2D's numerics, about 1.9e-3) remains. Measured x
// residuals at A = 0.04, 0.02, 0.01, 0.005: 5.0e-2, 1.3e-2, 4.2e-3, 1.9e-3 (ratios 3.8, 3.2, 2.2;
// chain: 5.5e-2, 1.5e-2, 4.8e-3, 2.8e-3). The test asks for a decrease by at least 2.5x for each of
// the first two halvings.
TEST(Box2DMountainCarParity, DeviationShrinksInTheSmallSlopeLimit) {
  double previous = 0;
  for (const char* amplitude : {"0.04", "0.02", "0.01"}) {
    const Deviation d = car_parity({{"hill_amplitude", amplitude}}, false);
    std::printf("[ parity ] box2d hill_amplitude %s: x %.3e, v %.3e\n", amplitude, d.first, d.second);
    if (previous > 0) {
      EXPECT_GT(previous / d.first, 2.5) << amplitude;
    }
    previous = d.first;
  }
}

/// Runs `actions` from `start` on both models. The wall event is a step that ends at the wall in
/// either model (eq. 33's car clamped to the bound, or Box2D's standing there with v = 0) and the
/// step that leaves it (eq. 33 restarts with a full step of gravity, Box2D with half): on those
/// both cars are restarted from Box2D's observed state (Box2D's v is a displacement per step, so
/// the engine is reset too) and nothing is compared. What remains is the dynamics between wall
/// contacts.
Deviation car_parity_between_wall_contacts(std::span<const double> start, const std::vector<int>& actions) {
  Deviation d;
  auto ref = make_environment("mountain_car", "analytic");
  auto sim = make_environment("mountain_car", "box2d");
  ref->set_state(start);
  sim->set_state(start);
  const double wall = MountainCarParams{}.min_position;
  double a[2], b[2];
  bool started_at_wall = false;
  for (int action : actions) {
    const bool ta = ref->step(action, a).terminated;
    const bool tb = sim->step(action, b).terminated;
    if (ta || tb) break;
    const bool ends_at_wall = (b[0] == wall && b[1] == 0) || a[0] == wall;
    if (ends_at_wall || started_at_wall) {
      ref->set_state(b);  // the wall event in either model: restart both cars from Box2D's state
      sim->set_state(b);
      started_at_wall = ends_at_wall;
      continue;
    }
    d.first = std::max(d.first, std::fabs(a[0] - b[0]));
    d.second = std::max(d.second, std::fabs(a[1] - b[1]));
    ++d.compared;
  }
  return d;
}

// At the wall eq. 33 stops the car at the bound (x = -1.2, v = 0) at a step boundary; Box2D's wall
// stops it within the step, and it starts back from rest (eq. 33 restarts with a full step of
// gravity, Box2D with half), so without re-synchronising the two run up to about |v| x 1 step
// apart afterwards (measured x 8.1e-2, v 3.1e-2). The test takes the event and the dynamics apart:
// over the 13 sequences that hit the wall the goal is reached on the same step (or one apart); the
// stop happens on the same step or one apart; and between wall contacts (both restarted from
// Box2D's state at each contact) the two agree within the off-wall tolerances (2e-2, 1e-3):
// measured x 1.5e-3, v 7.6e-5 over 1926 compared steps (chain: 5.4e-3, 2.4e-4).
TEST(Box2DMountainCarParity, StopsAtTheWallWithinAStep) {
  int sequences = 0;
  const Deviation d = car_parity({}, true, &sequences);
  Deviation between;
  for (const auto& start : kCarStarts)
    for (const auto& actions : car_sequences()) {
      if (!touches_wall(start, actions)) continue;
      const Deviation s = car_parity_between_wall_contacts(start, actions);
      between.first = std::max(between.first, s.first);
      between.second = std::max(between.second, s.second);
      between.compared += s.compared;
    }
  std::printf("[ parity ] box2d %d sequences hitting the wall: x %.3e, v %.3e; goal exact %d, band %d; "
              "between wall contacts (%d steps): x %.3e, v %.3e\n",
              sequences, d.compared > 0 ? d.first : 0.0, d.second, d.exact_terminations, d.band_terminations,
              between.compared, between.first, between.second);
  EXPECT_EQ(sequences, 13);
  EXPECT_EQ(d.other_terminations, 0);
  EXPECT_GT(between.compared, 500);
  EXPECT_LT(between.first, 2e-2);
  EXPECT_LT(between.second, 1e-3);
  // the stop itself: from the wall's neighbourhood in reverse the car is at -1.2 with v = 0 on the
  // step eq. 33 stops it, or the next one
  auto ref = make_environment("mountain_car", "analytic");
  auto sim = make_environment("mountain_car", "box2d");
  const double start[2] = {-1.1, -0.02};
  ref->set_state(start);
  sim->set_state(start);
  double a[2], b[2];
  int ref_stop = -1, sim_stop = -1;
  for (int t = 0; t < 20; ++t) {
    ref->step(0, a);
    sim->step(0, b);
    if (ref_stop < 0 && a[0] == -1.2 && a[1] == 0) ref_stop = t;
    if (sim_stop < 0 && b[0] == -1.2 && b[1] == 0) sim_stop = t;
  }
  ASSERT_GE(ref_stop, 0);
  ASSERT_GE(sim_stop, 0);
  EXPECT_LE(std::abs(ref_stop - sim_stop), 1);
}

// The frictionless car at rest at the valley bottom (cos 3x = 0, x = -pi/6) stays there: contact
// adds no spurious force. The tangent edge under it is level, so it does not move at all: measured
// over 1000 steps |x + pi/6| = 9.3e-9 (the float rounding of its start, 10.47 m, whose spacing is
// 9.5e-7 m = 4.8e-8 units) and |v| = 0; tolerances 1e-7 for both, about two float spacings. (The
// chain's lowest vertex lay 2.2e-4 units from -pi/6 and the car swung about it: 3.9e-4, 5.7e-5.)
TEST(Box2DMountainCar, RestsAtTheValleyBottom) {
  auto env = make_environment("mountain_car", "box2d");
  const double bottom[2] = {-kPi / 6, 0};
  env->set_state(bottom);
  double obs[2], worst_x = 0, worst_v = 0;
  for (int t = 0; t < 1000; ++t) {
    env->step(1, obs);
    worst_x = std::max(worst_x, std::fabs(obs[0] + kPi / 6));
    worst_v = std::max(worst_v, std::fabs(obs[1]));
  }
  std::printf("[ parity ] box2d valley rest over 1000 steps: |x + pi/6| %.3e, |v| %.3e\n", worst_x, worst_v);
  EXPECT_LT(worst_x, 1e-7);
  EXPECT_LT(worst_v, 1e-7);
}

// Frictionless and without rolling, coasting oscillations keep their amplitude: over 2000 steps (27
// swings) from (-0.9, 0) the mean of the last three left turning points is within 9.4e-4 units of the
// first three (chain: 1.2e-3; eq. 33: 2.4e-4); tolerance 1e-2. A friction coefficient of 0.01 would decelerate the
// car by 0.01 g tau^2 / s = 1.7e-3 units/step^2, two thirds of the hill's gravity term.
TEST(Box2DMountainCar, CoastingKeepsItsAmplitude) {
  auto env = make_environment("mountain_car", "box2d", {{"max_episode_steps", "100000"}});
  const double start[2] = {-0.9, 0};
  env->set_state(start);
  double obs[2], previous_v = 0;
  std::vector<double> left_turns;
  for (int t = 0; t < 2000; ++t) {
    env->step(1, obs);
    if (previous_v < 0 && obs[1] >= 0) left_turns.push_back(obs[0]);
    previous_v = obs[1];
  }
  ASSERT_GE(left_turns.size(), 20u);
  const size_t n = left_turns.size();
  const double first = (left_turns[0] + left_turns[1] + left_turns[2]) / 3;
  const double last = (left_turns[n - 1] + left_turns[n - 2] + left_turns[n - 3]) / 3;
  std::printf("[ parity ] box2d coasting: %zu left turning points, first %.5f, last %.5f\n", n, first, last);
  EXPECT_LT(std::fabs(last - first), 1e-2);
}

// The car stays on the hill: the Box2D steps after which it touches neither hill nor wall are
// counted over 5000 control steps of random actions (with resets) and 5000 i.i.d. training samples
// (sample, set, step; speeds up to the bound). Measured: 0 of 20000 Box2D steps (chain at 4
// substeps: 0 of 40000); tolerance 0.
TEST(Box2DMountainCar, StaysOnTheHill) {
  Box2DMountainCar env;
  double obs[2], state[2];
  env.reset(3, obs);
  Rng rng(4);
  for (int t = 0; t < 5000; ++t)
    if (env.step(rng.uniform_int(3), obs).done()) env.reset(obs);
  for (int i = 0; i < 5000; ++i) {
    env.sample_state(rng, state);
    env.set_state(state);
    env.step(rng.uniform_int(3), obs);
  }
  std::printf("[ parity ] box2d airborne Box2D steps: %ld of %d\n", env.dynamics().airborne_substeps(),
              10000 * env.params().substeps);
  EXPECT_EQ(env.dynamics().airborne_substeps(), 0);
}

TEST(Box2DMountainCar, ListsTheAnalyticParametersPlusTheWorlds) {
  const auto specs = find_environment("mountain_car", "box2d").params();
  std::vector<std::string> names;
  for (const auto& s : specs) names.push_back(s.name);
  for (const auto& s : find_environment("mountain_car", "analytic").params())
    EXPECT_NE(std::find(names.begin(), names.end(), s.name), names.end()) << s.name;
  for (const char* n : {"metres_per_unit", "hill_amplitude", "gravity", "hill_shape", "substeps"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  EXPECT_THROW(make_environment("mountain_car", "box2d", {{"terrain_segments", "100000"}}), InputError);
  EXPECT_THROW(make_environment("mountain_car", "box2d", {{"substeps", "1"}, {"metres_per_unit", "100"}}),
               InputError);
}

// ------------------------------------------------------------------------------------------------
// Every registered environment: step() and set_state() allocate nothing once warm
// ------------------------------------------------------------------------------------------------

class PhysicsHotLoop : public ::testing::TestWithParam<std::array<std::string, 2>> {};

std::vector<std::array<std::string, 2>> every_environment() {
  std::vector<std::array<std::string, 2>> out;
  for (const auto& e : environment_registry()) out.push_back({e.id, e.backend});
  return out;
}

TEST_P(PhysicsHotLoop, StepAndSetStateDoNotAllocate) {
  if (!testing::allocation_counting_available()) GTEST_SKIP() << "allocation counting needs the plain allocator";
  auto env = make_environment(GetParam()[0], GetParam()[1]);
  const EnvSpec& spec = env->spec();
  std::vector<double> obs(spec.observation.dim()), state(spec.state.dim());
  Rng rng(1);
  env->reset(1, obs);
  auto run = [&](int steps) {
    for (int t = 0; t < steps; ++t) {
      if (env->step(rng.uniform_int(spec.num_actions()), obs).done()) env->reset(obs);
      if (t % 10 == 0) {
        env->sample_state(rng, state);
        env->set_state(state);
      }
    }
  };
  run(2000);  // warm up the engines' pools and caches
  const long before = testing::allocation_count();
  run(2000);
  EXPECT_EQ(testing::allocation_count() - before, 0);
}

INSTANTIATE_TEST_SUITE_P(Backends, PhysicsHotLoop, ::testing::ValuesIn(every_environment()),
                         [](const auto& param_info) { return param_info.param[0] + "_" + param_info.param[1]; });

}  // namespace
}  // namespace cipg
