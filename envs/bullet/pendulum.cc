#include "envs/bullet/pendulum.h"

#include <cmath>

#include "core/error.h"
#include "core/interrupt.h"
#include "envs/bullet/engines.h"

namespace cipg {

void BulletPendulumParams::bind(ParamList& p) {
  PendulumParams::bind(p, "Bullet fixed steps (semi-implicit Euler) per control step");
  p.choice("formulation", formulation, {"multibody", "rigid_body"},
           "Bullet model: multibody (Featherstone, reduced coordinates) or rigid_body (slider + hinge constraints)");
  p.integer("solver_iterations", solver_iterations, "", "sequential-impulse iterations per Bullet step (rigid_body)",
            {1, 10000});
}

BulletPendulumDynamics::BulletPendulumDynamics(const Params& p) {
  const bullet::CartPoleBodies bodies{p.cart_mass, p.pole_mass, p.half_length, p.gravity};
  if (p.formulation == "multibody") {
    engine_ = bullet::make_multibody_cartpole(bodies);
  } else if (p.formulation == "rigid_body") {
    engine_ = bullet::make_rigid_body_cartpole(bodies, p.solver_iterations);
  } else {
    throw InputError("pendulum (bullet): formulation '" + p.formulation +
                     "' is invalid; expected one of: multibody, rigid_body");
  }
}

BulletPendulumDynamics::~BulletPendulumDynamics() = default;

void BulletPendulumDynamics::write(const Params&, const CartPoleState& s) { engine_->write(s); }

CartPoleState BulletPendulumDynamics::advance(const Params& p, const CartPoleState&, double force) {
  const double h = p.dt / p.substeps;
  for (int i = 0; i < p.substeps && !substep_interrupted(i); ++i) engine_->step(force, h);
  return engine_->read();
}

void register_bullet_pendulum() {
  EnvironmentEntry e = model_entry<PendulumRules, BulletPendulumDynamics>(
      "pendulum", "the same cart-pole simulated by Bullet 3.24 (double precision, btMultiBody)",
      {{"noise_amplitude", "0"}});
  e.sample_cost = 20;  // an engine step costs about 20 analytic ones (the scheduler's estimate)
  register_environment_beside_its_id(std::move(e));
}

}  // namespace cipg
