#include "envs/bullet/cartpole.h"

#include "core/error.h"
#include "core/interrupt.h"
#include "envs/bullet/engines.h"

namespace cipg {

void BulletCartPoleParams::bind(ParamList& p) {
  CartPoleParams::bind(p);
  p.integer("substeps", substeps, "", "Bullet fixed steps (semi-implicit Euler) per control step", {1, 1000000});
}

// The spec's observation box rests on how far one control step can move the cart and the pole.
// Bullet's substeps move a position by tau v + tau^2 a (n + 1) / (2n) under a constant acceleration
// a, never more than Gymnasium's semi-implicit step (tau v + tau^2 a), so the spec is that one's.
EnvSpec BulletCartPoleDynamics::spec(const Params& p) {
  require_input(p.integrator == CartPoleIntegrator::kEuler,
                "cartpole (bullet): integrator selects the analytic model's kinematics; Bullet integrates with "
                "its own semi-implicit Euler steps (set substeps), so integrator must stay 'euler'");
  CartPoleParams kinematics = p;
  kinematics.integrator = CartPoleIntegrator::kSemiImplicitEuler;
  return CartPoleRules::spec(kinematics, "bullet");
}

BulletCartPoleDynamics::BulletCartPoleDynamics(const Params& p)
    : engine_(bullet::make_multibody_cartpole({p.cart_mass, p.pole_mass, p.half_length, p.gravity})) {}

BulletCartPoleDynamics::~BulletCartPoleDynamics() = default;

void BulletCartPoleDynamics::write(const Params&, const CartPoleState& s) { engine_->write(s); }

CartPoleState BulletCartPoleDynamics::advance(const Params& p, const CartPoleState&, double force) {
  const double h = p.tau / p.substeps;
  for (int i = 0; i < p.substeps && !substep_interrupted(i); ++i) engine_->step(force, h);
  return engine_->read();
}

void register_bullet_cartpole() {
  EnvironmentEntry e = model_entry<CartPoleRules, BulletCartPoleDynamics>(
      "cartpole", "CartPole-v1's cart and pole simulated by Bullet 3.24 (btMultiBody)");
  e.sample_cost = 20;  // an engine step costs about 20 analytic ones (the scheduler's estimate)
  register_environment_beside_its_id(std::move(e));
}

}  // namespace cipg
