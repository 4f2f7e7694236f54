#pragma once
// Gymnasium's CartPole-v1 (Barto, Sutton & Anderson 1983): its rules, written once for every
// backend, and the analytic reference model.
//
// A cart of mass M on a frictionless track, a uniform pole of mass m and half-length l, a force
// of +-F on the cart (two actions: push left, push right). With total mass T = m + M and
// polemass_length P = m l, one control step of tau seconds computes
//   temp     = (F + P th_d^2 sin th) / T
//   theta_dd = (g sin th - cos th temp) / (l (4/3 - m cos^2 th / T))
//   x_dd     = temp - P theta_dd cos th / T
// and advances (x, x_dot, theta, theta_dot) with explicit Euler (every position and rate from
// the old state), or with Gymnasium's optional semi-implicit Euler (rates first, then positions
// with the new rates), in Gymnasium's floating-point operation order so that the two agree to the
// last bit. Terminal when |x| > x_threshold or |theta| > theta_threshold after a step; reward 1 on
// every step, the terminating one included. These are the equations of motion of the paper's
// pendulum (envs/pendulum/pendulum.h; theta from upright, positive leaning toward +x) with other constants,
// two actions and Euler steps; the state and observation order is Gymnasium's (x, x_dot, theta,
// theta_dot), not the pendulum's.

#include <span>
#include <string>
#include <vector>

#include "core/params.h"
#include "envs/environment.h"
#include "envs/model.h"
#include "envs/pendulum/pendulum.h"

namespace cipg {

/// Kinematics of one cart-pole step (Gymnasium's kinematics_integrator).
enum class CartPoleIntegrator { kEuler, kSemiImplicitEuler };

/// Parameters of Gymnasium's cart-pole; defaults reproduce CartPole-v1.
struct CartPoleParams {
  double gravity = 9.8;           ///< m/s^2 [Gymnasium gravity]
  double cart_mass = 1.0;         ///< M, kg [Gymnasium masscart]
  double pole_mass = 0.1;         ///< m, kg [Gymnasium masspole]
  double half_length = 0.5;       ///< l, m: half the pole length [Gymnasium length]
  double force_magnitude = 10.0;  ///< N: actions push with -F, +F [Gymnasium force_mag]
  double tau = 0.02;              ///< s per control step [Gymnasium tau]
  CartPoleIntegrator integrator = CartPoleIntegrator::kEuler;  ///< [Gymnasium kinematics_integrator "euler"]
  double theta_threshold = 12 * 2 * 3.141592653589793 / 360;  ///< rad: terminal beyond it (12 deg) [Gymnasium]
  double x_threshold = 2.4;       ///< m: terminal beyond it [Gymnasium]
  double start_range = 0.05;      ///< every start component ~ U[-r, r] [Gymnasium]
  double sample_velocity_range = 2.0;  ///< training x_dot ~ U[-r, r] m/s [choice]
  double sample_rate_range = 3.0;      ///< training theta_dot ~ U[-r, r] rad/s [choice]
  int max_episode_steps = 500;    ///< truncation limit [Gymnasium CartPole-v1]

  /// Registers the fields for listing, validation and assignment.
  void bind(ParamList& p);
};

/// Writes `s` as a Gymnasium-ordered state array (x, x_dot, theta, theta_dot).
void write_gym_cartpole_state(const CartPoleState& s, std::span<double> state);
/// Reads a Gymnasium-ordered state array (x, x_dot, theta, theta_dot).
CartPoleState read_gym_cartpole_state(std::span<const double> state);

/// Force (N) of action 0 (push left, -F) or 1 (push right, +F).
double cartpole_force(const CartPoleParams& p, int action);
/// One control step of Gymnasium's cart-pole under `force` (N), with the kinematics of `p.integrator`.
CartPoleState cartpole_step(const CartPoleParams& p, const CartPoleState& s, double force);
/// True when `s` is beyond the position or angle threshold (Gymnasium's termination test).
bool cartpole_failed(const CartPoleParams& p, const CartPoleState& s);

/// Draws the cart, the pole, the track and its failure limits (shared by every cart-pole backend).
void describe_gym_cartpole(const CartPoleParams& p, const CartPoleState& s, double force, Scene& scene);

/// Gymnasium's cart-pole rules, shared by every backend and its SIMD batch (envs/model.h).
struct CartPoleRules {
  using Params = CartPoleParams;
  using State = CartPoleState;
  /// State = observation = (x, x_dot, theta, theta_dot), actions push left and right; validates `p`.
  static EnvSpec spec(const Params& p, std::string backend);
  /// Every component ~ U[-start_range, start_range].
  static void start_state(const Params& p, Rng& rng, std::span<double> state);
  /// Uniform over the non-failed positions and angles and the sample velocity ranges.
  static void sample_state(const Params& p, Rng& rng, std::span<double> state);
  /// Force (N) of action 0 (-F) or 1 (+F).
  static double input(const Params& p, int action, Rng&) { return cartpole_force(p, action); }
  static State read(std::span<const double> state) { return read_gym_cartpole_state(state); }
  static void write(const State& s, std::span<double> state) { write_gym_cartpole_state(s, state); }
  static void observe(const Params&, const State& s, std::span<double> o) { write_gym_cartpole_state(s, o); }
  /// Beyond the position or angle threshold.
  static bool terminal(const Params& p, const State& s) { return cartpole_failed(p, s); }
  /// 1 on every step, the terminating one included.
  static double reward(const Params&, bool) { return 1.0; }
  static void describe(const Params& p, const State& s, double force, Scene& scene) {
    describe_gym_cartpole(p, s, force, scene);
  }
};

/// The analytic dynamics: one step of Gymnasium's equations with the kinematics of `integrator`.
struct CartPoleEuler {
  using Params = CartPoleParams;
  static constexpr const char* kBackend = "analytic";
  explicit CartPoleEuler(const Params&) {}
  void write(const Params&, const CartPoleState&) {}
  CartPoleState advance(const Params& p, const CartPoleState& s, double force) const {
    return cartpole_step(p, s, force);
  }
};

/// The analytic Gymnasium cart-pole.
using CartPole = ModelEnvironment<CartPoleRules, CartPoleEuler>;

/// One SIMD step of the cart-pole over the state rows (x, x_dot, theta, theta_dot) (envs/simd_batch.h).
void cartpole_batch_step(const CartPoleParams& p, double* const* rows, const double* force, double* done, int count);
/// Appends the analytic cart-pole's registry entry (with its SIMD batch) to `entries` (envs/registry.cc).
void register_cartpole(std::vector<EnvironmentEntry>& entries);

}  // namespace cipg
