#pragma once
// The inverted pendulum on a cart (paper Sec. V.B, eq. 31) simulated by Bullet Physics 3.24 in
// double precision.
//
// The physical system is the one the analytic model integrates: a cart of mass M on a frictionless
// prismatic joint along x, a uniform rod of mass m and length 2l (inertia m (2l)^2 / 12 about its
// centre) on a frictionless revolute joint at the cart, gravity g along -y, no damping, no sleeping.
// The action's force F = action force + U[-noise, noise] (drawn by pendulum_force from the
// environment's RNG) pushes the cart along +x for the whole control step dt; positive theta leans
// the pole toward +x, so the pole obeys eq. 31:
//   theta_dd = (g sin th - a m l th_d^2 sin(2 th)/2 - a cos(th) F) / (4l/3 - a m l cos^2 th),  a = 1/(m+M)
// Bullet advances `substeps` fixed steps of dt / substeps per control step with its semi-implicit
// (symplectic) Euler integrator, so its error against the exact solution is first order in the
// substep (docs/physics.md gives the measured parity and speed).
//
// Two Bullet formulations of the same system are available (parameter `formulation`):
//   multibody  (default) btMultiBody, Featherstone's reduced coordinates: the state is the joint
//              coordinates (x, theta) and their rates, the joints are exact by construction;
//   rigid_body btRigidBody cart and pole in maximal coordinates held by a btSliderConstraint (cart
//              on the track) and a btHingeConstraint (pole on the cart), solved by sequential impulses.
// State (theta, theta_dot, x, x_dot), observation (theta, theta_dot), rewards, failure (|theta| > pi/2
// after a step: terminal, reward -1), start and training distributions are the pendulum's rules
// (PendulumRules, envs/pendulum/pendulum.h). The Bullet worlds are those of envs/bullet/engines.h
// (shared with Gymnasium's cart-pole, envs/bullet/cartpole.h); engine types stay inside envs/bullet/engines.cc.

#include <memory>
#include <string>

#include "envs/pendulum/pendulum.h"

namespace cipg {

namespace bullet {
class CartPoleEngine;
}  // namespace bullet

/// Parameters of the Bullet cart-pole: the analytic pendulum's (same names, units and defaults; `substeps`
/// counts Bullet steps here) plus the engine's.
struct BulletPendulumParams : PendulumParams {
  /// "multibody" (btMultiBody, reduced coordinates) or "rigid_body" (btRigidBody + constraints).
  std::string formulation = "multibody";
  /// Sequential-impulse iterations per Bullet step; used by "rigid_body" only [Bullet's default 10].
  int solver_iterations = 10;

  /// Defaults of the analytic model except `substeps`, the coarsest Bullet step that keeps the parity
  /// tolerance of docs/physics.md.
  BulletPendulumParams() { substeps = 10; }

  /// Registers the fields (the analytic pendulum's, then Bullet's) for listing, validation and assignment.
  void bind(ParamList& p);
};

/// How the pendulum advances in Bullet: `substeps` Bullet steps of the formulation's world per control
/// step under the held force (the rules are PendulumRules').
class BulletPendulumDynamics {
 public:
  using Params = BulletPendulumParams;
  static constexpr const char* kBackend = "bullet";
  /// Builds the Bullet world of the formulation; throws InputError on an unknown one.
  explicit BulletPendulumDynamics(const Params& p);
  ~BulletPendulumDynamics();
  BulletPendulumDynamics(const BulletPendulumDynamics&) = delete;
  BulletPendulumDynamics& operator=(const BulletPendulumDynamics&) = delete;
  /// Places cart and pole in state `s` at rest of any solver history.
  void write(const Params& p, const CartPoleState& s);
  /// `substeps` Bullet steps under `force`; the state read back.
  CartPoleState advance(const Params& p, const CartPoleState& s, double force);

 private:
  std::unique_ptr<bullet::CartPoleEngine> engine_;
};

/// The inverted pendulum simulated by Bullet (see the file comment).
using BulletPendulum = ModelEnvironment<PendulumRules, BulletPendulumDynamics>;

/// Registers (pendulum, bullet) beside the pendulum's other backends (register_bullet_environments() calls it).
void register_bullet_pendulum();

}  // namespace cipg
