#pragma once
// The inverted pendulum on a cart (paper Sec. V.B, eq. 31), the analytic reference model.
//
// Pole angle theta from upright (rad, positive leaning toward +x), rate theta_dot (rad/s); a cart
// of mass M on a frictionless track, a uniform rod of mass m and length 2l, force F (N) on the cart:
//   theta_dd = (g sin th - a m l th_d^2 sin(2 th)/2 - a cos(th) F) / (4l/3 - a m l cos^2 th),  a = 1/(m+M)
//   x_dd     = a (F + m l (th_d^2 sin th - th_dd cos th))
// The second line is the cart equation of the same system; eq. 31 does not depend on x or x_dot,
// so the pole's trajectory is exactly the paper's, and the cart comes along for the physics
// backend and the renderer. Each 0.1 s control step holds F = action force + U[-noise, noise] and
// integrates the four states with classical RK4 over `substeps` equal substeps.
// Failure (terminal, reward -1) when |theta| > pi/2 after a step; reward 0 otherwise.

#include <array>

#include "core/params.h"
#include "envs/environment.h"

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
/// EnvSpec of a pendulum backend: state (theta, theta_dot, x, x_dot), observation (theta, theta_dot).
EnvSpec pendulum_spec(const PendulumParams& p, std::string backend);

/// The analytic inverted pendulum (RK4 on eq. 31 plus the cart).
class Pendulum final : public Environment {
 public:
  explicit Pendulum(const PendulumParams& params = {});

  const EnvSpec& spec() const override { return spec_; }
  void get_state(std::span<double> state) const override;
  void observe(std::span<double> observation) const override;
  void sample_state(Rng& rng, std::span<double> state) const override;
  void describe(Scene& scene) const override;

  /// The parameters this instance was built with.
  const PendulumParams& params() const { return params_; }

 protected:
  void sample_start_state(Rng& rng, std::span<double> state) const override;
  void write_state(std::span<const double> state) override;
  StepResult advance(int action) override;

 private:
  PendulumParams params_;
  EnvSpec spec_;
  CartPoleState state_;
  double last_force_ = 0;
};

/// Training-state distribution shared by every pendulum backend.
void pendulum_sample_state(const PendulumParams& p, Rng& rng, std::span<double> state);
/// Start-state distribution shared by every pendulum backend.
void pendulum_start_state(const PendulumParams& p, Rng& rng, std::span<double> state);
/// Applied force of `action` including noise drawn from `rng` (N).
double pendulum_force(const PendulumParams& p, int action, Rng& rng);

}  // namespace cipg
