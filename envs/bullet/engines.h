#pragma once
// Private to the Bullet backends (envs/bullet/pendulum.cc, envs/bullet/cartpole.cc,
// envs/bullet/acrobot.cc): their Bullet worlds behind interfaces with no Bullet type in them.
// Bullet Physics 3.24 in double precision; the engine headers are included by
// envs/bullet/engines.cc only. No damping, no sleeping, nothing collides.
//
// Cart-pole (the paper's pendulum and Gymnasium's CartPole-v1 are the same physical system with
// other constants): a cart of mass M on a frictionless prismatic joint along x, a uniform rod of
// mass m and length 2l (inertia m (2l)^2 / 12 about its centre) on a frictionless revolute joint at
// the cart, gravity g along -y. Positive theta leans the pole toward +x; a positive force pushes
// the cart along +x.
//
// Acrobot (Gymnasium's Acrobot-v1): two links in a vertical plane on revolute joints about the same
// axis, the first hanging from a fixed pivot; at zero angles both hang straight down; a positive
// angle turns a link counterclockwise seen from +z (from -y toward +x); the torque acts on the
// second joint, between the links.

#include <memory>

#include "envs/acrobot/acrobot.h"
#include "envs/pendulum/pendulum.h"

namespace cipg::bullet {

/// The constants of a cart-pole's bodies, the same for every formulation.
struct CartPoleBodies {
  double cart_mass = 0;    ///< M, kg
  double pole_mass = 0;    ///< m, kg
  double half_length = 0;  ///< l, m: half the pole length
  double gravity = 0;      ///< g, m/s^2 along -y
};

/// A Bullet world holding one cart-pole.
class CartPoleEngine {
 public:
  virtual ~CartPoleEngine() = default;
  /// Places cart and pole in state `s` at rest of any solver history.
  virtual void write(const CartPoleState& s) = 0;
  /// Advances one Bullet step of `h` seconds with `force` (N) on the cart along +x.
  virtual void step(double force, double h) = 0;
  /// Reads the current state.
  virtual CartPoleState read() const = 0;
};

/// Featherstone btMultiBody in reduced coordinates: the joint coordinates are exactly (x, theta).
std::unique_ptr<CartPoleEngine> make_multibody_cartpole(const CartPoleBodies& b);
/// btRigidBody cart and pole held by a slider and a hinge, `iterations` sequential-impulse iterations.
std::unique_ptr<CartPoleEngine> make_rigid_body_cartpole(const CartPoleBodies& b, int iterations);

/// A Bullet world holding one acrobot: a fixed-base btMultiBody of two links whose joint
/// coordinates are exactly (theta1, theta2).
class AcrobotEngine {
 public:
  /// Builds the two links from the masses, lengths, centres of mass, inertias and gravity of `p`.
  explicit AcrobotEngine(const AcrobotParams& p);
  ~AcrobotEngine();
  AcrobotEngine(const AcrobotEngine&) = delete;
  AcrobotEngine& operator=(const AcrobotEngine&) = delete;

  /// Sets the joint positions and velocities to exactly `s` and clears pending torques.
  void write(const AcrobotState& s);
  /// Advances one Bullet step of `h` seconds with `torque` (N m) on the second joint.
  void step(double torque, double h);
  /// Reads the joint positions and velocities.
  AcrobotState read() const;

 private:
  struct World;
  std::unique_ptr<World> world_;
};

}  // namespace cipg::bullet
