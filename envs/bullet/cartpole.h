#pragma once
// Gymnasium's CartPole-v1 simulated by Bullet Physics 3.24 in double precision.
//
// The physical system is the one Gymnasium's equations describe exactly (envs/cartpole/cartpole.h): a cart
// of mass M on a frictionless prismatic joint along x, a uniform rod of mass m and length 2l
// (inertia m (2l)^2 / 12 about its centre) on a frictionless revolute joint at the cart, gravity g
// along -y, no damping, no sleeping. It is the paper pendulum's Bullet world (envs/bullet/pendulum.h,
// the btMultiBody formulation, shared through envs/bullet/engines.h) with Gymnasium's constants.
// Action 0 pushes the cart with -F, action 1 with +F for the whole control step tau; positive
// theta leans the pole toward +x, and a positive force tips the upright pole toward -theta.
// Bullet advances `substeps` fixed steps of tau / substeps per control step with its semi-implicit
// (symplectic) Euler integrator, so its error against the exact motion is first order in the
// substep, where Gymnasium's explicit Euler is first order in tau. With one substep it is exactly
// Gymnasium's optional semi-implicit Euler (to rounding); parity in tests/test_gym_parity.cc.
// State and observation (x, x_dot, theta, theta_dot), termination (|x| > 2.4 m or |theta| > 12 deg
// after a step), reward 1 per step, start and training distributions are those of the analytic
// model (shared helpers of envs/cartpole/cartpole.h). Engine types stay inside envs/bullet/engines.cc.

#include <memory>

#include "envs/cartpole/cartpole.h"

namespace cipg {

namespace bullet {
class CartPoleEngine;
}  // namespace bullet

/// Parameters of the Bullet CartPole-v1: the analytic model's (same names, units and defaults) plus
/// the Bullet steps per control step. `integrator` is the analytic model's kinematics; Bullet has its
/// own, so only the default ("euler", the task's definition) is accepted.
struct BulletCartPoleParams : CartPoleParams {
  /// Bullet fixed steps per control step: the coarsest whose worst one-step error against the exact
  /// motion over the training states is below CartPole-v1's own Euler error (1 substep ties it).
  int substeps = 2;

  /// Registers the fields (the analytic model's, then Bullet's) for listing, validation and assignment.
  void bind(ParamList& p);
};

/// Gymnasium's cart-pole simulated by Bullet (see the file comment).
class BulletCartPole final : public Environment {
 public:
  /// Builds the Bullet world of the cart-pole; throws InputError on invalid parameters.
  explicit BulletCartPole(const BulletCartPoleParams& params = {});
  ~BulletCartPole() override;
  BulletCartPole(const BulletCartPole&) = delete;
  BulletCartPole& operator=(const BulletCartPole&) = delete;

  const EnvSpec& spec() const override { return spec_; }
  void get_state(std::span<double> state) const override;
  void observe(std::span<double> observation) const override;
  void sample_state(Rng& rng, std::span<double> state) const override;
  void describe(Scene& scene) const override;

  /// The parameters this instance was built with.
  const BulletCartPoleParams& params() const { return params_; }

 protected:
  void sample_start_state(Rng& rng, std::span<double> state) const override;
  void write_state(std::span<const double> state) override;
  StepResult advance(int action) override;

 private:
  BulletCartPoleParams params_;
  EnvSpec spec_;
  std::unique_ptr<bullet::CartPoleEngine> engine_;
  CartPoleState state_;  ///< read back from Bullet after each step (exactly the written state after set_state)
  double last_force_ = 0;
};

}  // namespace cipg
