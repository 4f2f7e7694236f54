#pragma once
// The inverted pendulum on a cart (paper Sec. V.B, eq. 31): its rules, written once for every
// backend, and the analytic reference model.
//
// Pole angle theta from upright (rad, positive leaning toward +x), rate theta_dot (rad/s); a cart
// of mass M on a frictionless track, a uniform rod of mass m and length 2l, force F (N) on the cart:
//   theta_dd = (g sin th - a m l th_d^2 sin(2 th)/2 - a cos(th) F) / (4l/3 - a m l cos^2 th),  a = 1/(m+M)
//   x_dd     = a (F + m l (th_d^2 sin th - th_dd cos th))
// The second line is the cart equation of the same system; eq. 31 does not depend on x or x_dot,
// so the pole's trajectory is exactly the paper's, and the cart comes along for the physics
// backend and the renderer. Each 0.1 s control step holds F = action force + U[-noise, noise] and
// the analytic model integrates the four states with classical RK4 over `substeps` equal substeps.
// Failure (terminal, reward -1) when |theta| > failure_angle (pi/2) after a step; reward 0 otherwise.
// State (theta, theta_dot, x, x_dot); observation (theta, theta_dot).

#include <span>
#include <string>
#include <vector>

#include "core/params.h"
#include "envs/environment.h"
#include "envs/model.h"

namespace cipg {

/// Parameters of the cart-pole; defaults reproduce the paper (docs/models.md).
struct PendulumParams {
  double gravity = 9.8;          ///< m/s^2 [paper reads 9.84 in the OCR; SPEC choice 9.8]
  double pole_mass = 2.0;        ///< m, kg [paper]
  double cart_mass = 8.0;        ///< M, kg [paper]
  double half_length = 0.5;      ///< l, m: half the pole length [paper]
  double force_magnitude = 50.0; ///< N: actions are -F, 0, +F [paper]
  double noise_amplitude = 10.0; ///< N: uniform force noise in [-a, a]; 0 switches it off [paper]
  double dt = 0.1;               ///< s per control step [paper]
  int substeps = 2;              ///< RK4 substeps per control step (one-step error <= 4.7e-6 rad; see docs/models.md)
  double failure_angle = 1.5707963267948966;  ///< rad: terminal when |theta| exceeds it [paper]
  double start_range = 0.2;      ///< start theta, theta_dot ~ U[-r, r] [choice]
  double sample_rate_range = 2.0;  ///< training theta_dot ~ U[-r, r] rad/s (theta ~ U[-pi/2, pi/2]) [choice]
  int max_episode_steps = 3000;  ///< evaluation horizon [paper]

  /// Registers the fields for listing, validation and assignment; a physics backend that reuses the
  /// struct passes what its `substeps` mean.
  void bind(ParamList& p, const std::string& substeps_doc = "RK4 substeps per control step");
};

/// Cart-pole state in the order of EnvSpec::state.
struct CartPoleState {
  double theta = 0, theta_dot = 0, x = 0, x_dot = 0;
};

/// Writes `s` as a state array (theta, theta_dot, x, x_dot).
void write_cartpole_state(const CartPoleState& s, std::span<double> state);
/// Writes the observation (theta, theta_dot) of `s`.
void write_cartpole_observation(const CartPoleState& s, std::span<double> observation);
/// Reads a state array (theta, theta_dot, x, x_dot).
CartPoleState read_cartpole_state(std::span<const double> state);

/// Time derivative of the cart-pole state under force `force` (N).
CartPoleState cartpole_derivative(const PendulumParams& p, const CartPoleState& s, double force);
/// Integrates `duration` seconds under constant `force` with `substeps` RK4 steps.
CartPoleState cartpole_integrate(const PendulumParams& p, CartPoleState s, double force, double duration,
                                 int substeps);
/// Total mechanical energy (J) of the cart-pole (potential zero at the pivot height).
double cartpole_energy(const PendulumParams& p, const CartPoleState& s);
/// Horizontal momentum (kg m/s), conserved when F = 0.
double cartpole_momentum(const PendulumParams& p, const CartPoleState& s);
/// Draws the cart-pole of `p` in state `s` (shared by every pendulum backend).
void describe_cartpole(const PendulumParams& p, const CartPoleState& s, double applied_force, Scene& scene);

/// The pendulum's rules, shared by every backend and its SIMD batch (envs/model.h).
struct PendulumRules {
  using Params = PendulumParams;
  using State = CartPoleState;
  /// State (theta, theta_dot, x, x_dot), observation (theta, theta_dot), three forces; validates `p`.
  static EnvSpec spec(const Params& p, std::string backend);
  /// theta, theta_dot ~ U[-start_range, start_range], the cart at rest at 0.
  static void start_state(const Params& p, Rng& rng, std::span<double> state);
  /// theta ~ U[-failure_angle, failure_angle], theta_dot ~ U[-sample_rate_range, sample_rate_range], the cart at rest.
  static void sample_state(const Params& p, Rng& rng, std::span<double> state);
  /// Force (N) of action 0, 1, 2 (-F, 0, +F) plus the uniform noise drawn from `rng`.
  static double input(const Params& p, int action, Rng& rng);
  static State read(std::span<const double> state) { return read_cartpole_state(state); }
  static void write(const State& s, std::span<double> state) { write_cartpole_state(s, state); }
  static void observe(const Params&, const State& s, std::span<double> o) { write_cartpole_observation(s, o); }
  /// |theta| beyond the failure angle.
  static bool terminal(const Params& p, const State& s);
  /// -1 on failure, 0 otherwise.
  static double reward(const Params&, bool terminated) { return terminated ? -1.0 : 0.0; }
  static void describe(const Params& p, const State& s, double force, Scene& scene) {
    describe_cartpole(p, s, force, scene);
  }
};

/// The analytic dynamics: RK4 on eq. 31 plus the cart, `substeps` substeps per control step.
struct PendulumRk4 {
  using Params = PendulumParams;
  static constexpr const char* kBackend = "analytic";
  explicit PendulumRk4(const Params&) {}
  void write(const Params&, const CartPoleState&) {}
  CartPoleState advance(const Params& p, const CartPoleState& s, double force) const {
    return cartpole_integrate(p, s, force, p.dt, p.substeps);
  }
};

/// The analytic inverted pendulum.
using Pendulum = ModelEnvironment<PendulumRules, PendulumRk4>;

/// One SIMD step of the analytic pendulum over state rows (envs/simd_batch.h): the RK4 of
/// cartpole_integrate on (theta, theta_dot, x, x_dot) under the held forces, in its operation order.
void pendulum_batch_step(const PendulumParams& p, double* const* rows, const double* force, double* done, int count);
/// Appends the analytic pendulum's registry entry (with its SIMD batch) to `entries` (envs/registry.cc).
void register_pendulum(std::vector<EnvironmentEntry>& entries);

}  // namespace cipg
