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
// model (CartPoleRules, envs/cartpole/cartpole.h). Engine types stay inside envs/bullet/engines.cc.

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

/// How the cart-pole advances in Bullet: `substeps` Bullet steps of its btMultiBody per control step
/// under the held force (the rules are CartPoleRules').
class BulletCartPoleDynamics {
 public:
  using Params = BulletCartPoleParams;
  static constexpr const char* kBackend = "bullet";
  /// The cart-pole's spec, its observation box that of the semi-implicit kinematics (see the .cc);
  /// `integrator` must stay "euler" (InputError otherwise).
  static EnvSpec spec(const Params& p);
  /// Builds the Bullet world of the cart-pole.
  explicit BulletCartPoleDynamics(const Params& p);
  ~BulletCartPoleDynamics();
  BulletCartPoleDynamics(const BulletCartPoleDynamics&) = delete;
  BulletCartPoleDynamics& operator=(const BulletCartPoleDynamics&) = delete;
  /// Places cart and pole in state `s`.
  void write(const Params& p, const CartPoleState& s);
  /// `substeps` Bullet steps under `force`; the state read back.
  CartPoleState advance(const Params& p, const CartPoleState& s, double force);

 private:
  std::unique_ptr<bullet::CartPoleEngine> engine_;
};

/// Gymnasium's cart-pole simulated by Bullet (see the file comment).
using BulletCartPole = ModelEnvironment<CartPoleRules, BulletCartPoleDynamics>;

/// Registers (cartpole, bullet) beside the cart-pole's other backends (register_bullet_environments() calls it).
void register_bullet_cartpole();

}  // namespace cipg
