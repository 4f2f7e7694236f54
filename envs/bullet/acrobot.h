#pragma once
// Gymnasium's Acrobot-v1 simulated by Bullet Physics 3.24 in double precision.
//
// The physical system whose exact equations of motion are Gymnasium's "book" dynamics
// (envs/acrobot/acrobot.h): a btMultiBody with a fixed base and two links on revolute joints about the same
// axis (z), the first hanging from the pivot; link masses m1, m2, the first link's length l1,
// centres of mass lc1, lc2 from the joints, moments of inertia I1, I2 about the centres of mass
// (about the joint axis), gravity g along -y, no damping, no sleeping, no collision between the
// links. theta1 = 0 hangs straight down and a positive angle turns a link from -y toward +x;
// theta2 is the second link's angle relative to the first. The action's torque (acrobot_torque:
// -tau, 0, +tau plus optional noise) acts on the second joint for the whole control step dt, as
// addJointTorque before each of `substeps` Bullet steps of dt / substeps (Bullet's semi-implicit
// Euler: its error against the exact motion is first order in the substep; parity in
// tests/test_gym_parity.cc).
// After each control step the joint positions and velocities are read back, the angles wrapped
// into [-pi, pi] and the rates clipped to +-max_vel as Gymnasium does, and written back to Bullet.
// State, observation, terminal test, rewards (-1 per step, 0 on the terminal one), start and
// training distributions are the acrobot's rules (AcrobotRules, envs/acrobot/acrobot.h).
// Engine types stay inside envs/bullet/engines.cc.

#include <memory>

#include "envs/acrobot/acrobot.h"

namespace cipg {

namespace bullet {
class AcrobotEngine;
}  // namespace bullet

/// Parameters of the Bullet Acrobot-v1: the analytic model's (same names, units and defaults) plus the
/// Bullet steps per control step. Only the "book" dynamics is a physical system, so `dynamics`
/// must stay "book"; link_length_2 is drawing only, as in the analytic model.
struct BulletAcrobotParams : AcrobotParams {
  /// Bullet fixed steps per control step: the coarsest whose worst one-step error against the exact
  /// motion over the training states is below Acrobot-v1's own RK4 error (34 is not).
  int substeps = 35;

  /// Registers the fields (the analytic model's, then Bullet's) for listing, validation and assignment.
  void bind(ParamList& p);
};

/// How the acrobot advances in Bullet: `substeps` Bullet steps of its two-link btMultiBody per control
/// step under the held torque (the rules, Gymnasium's wrap and clip included, are AcrobotRules').
class BulletAcrobotDynamics {
 public:
  using Params = BulletAcrobotParams;
  static constexpr const char* kBackend = "bullet";
  /// The acrobot's spec; only the "book" dynamics is accepted (InputError otherwise).
  static EnvSpec spec(const Params& p);
  /// Builds the Bullet world of the acrobot.
  explicit BulletAcrobotDynamics(const Params& p);
  ~BulletAcrobotDynamics();
  BulletAcrobotDynamics(const BulletAcrobotDynamics&) = delete;
  BulletAcrobotDynamics& operator=(const BulletAcrobotDynamics&) = delete;
  /// Sets the joint positions and velocities to exactly `s`.
  void write(const Params& p, const AcrobotState& s);
  /// `substeps` Bullet steps under `torque`; the joint coordinates read back.
  AcrobotState advance(const Params& p, const AcrobotState& s, double torque);

 private:
  std::unique_ptr<bullet::AcrobotEngine> engine_;
};

/// Gymnasium's acrobot simulated by Bullet (see the file comment).
using BulletAcrobot = ModelEnvironment<AcrobotRules, BulletAcrobotDynamics>;

/// Registers (acrobot, bullet) beside the acrobot's other backends (register_bullet_environments() calls it).
void register_bullet_acrobot();

}  // namespace cipg
