#include "envs/bullet/cartpole.h"

#include "core/error.h"
#include "core/interrupt.h"
#include "envs/bullet/engines.h"

namespace cipg {

void BulletCartPoleParams::bind(ParamList& p) {
  CartPoleParams::bind(p);
  p.integer("substeps", substeps, "", "Bullet fixed steps (semi-implicit Euler) per control step", {1, 1000000});
}

namespace {

// The spec's observation box rests on how far one control step can move the cart and the pole.
// Bullet's substeps move a position by tau v + tau^2 a (n + 1) / (2n) under a constant acceleration
// a, never more than Gymnasium's semi-implicit step (tau v + tau^2 a), so the spec is that one's.
EnvSpec bullet_cartpole_spec(const BulletCartPoleParams& p) {
  require_input(p.integrator == CartPoleIntegrator::kEuler,
                "cartpole (bullet): integrator selects the analytic model's kinematics; Bullet integrates with "
                "its own semi-implicit Euler steps (set substeps), so integrator must stay 'euler'");
  CartPoleParams kinematics = p;
  kinematics.integrator = CartPoleIntegrator::kSemiImplicitEuler;
  return cartpole_spec(kinematics, "bullet");
}

}  // namespace

BulletCartPole::BulletCartPole(const BulletCartPoleParams& params)
    : params_(params), spec_(bullet_cartpole_spec(params)) {
  engine_ = bullet::make_multibody_cartpole({params_.cart_mass, params_.pole_mass, params_.half_length, params_.gravity});
  engine_->write(state_);
}

BulletCartPole::~BulletCartPole() = default;

void BulletCartPole::get_state(std::span<double> state) const { write_gym_cartpole_state(state_, state); }

void BulletCartPole::observe(std::span<double> observation) const { write_gym_cartpole_state(state_, observation); }

void BulletCartPole::write_state(std::span<const double> state) {
  state_ = read_gym_cartpole_state(state);
  engine_->write(state_);
  last_force_ = 0;
}

void BulletCartPole::sample_state(Rng& rng, std::span<double> state) const {
  cartpole_sample_state(params_, rng, state);
}

void BulletCartPole::sample_start_state(Rng& rng, std::span<double> state) const {
  cartpole_start_state(params_, rng, state);
}

StepResult BulletCartPole::advance(int action) {
  last_force_ = cartpole_force(params_, action);
  const double h = params_.tau / params_.substeps;
  for (int i = 0; i < params_.substeps && !substep_interrupted(i); ++i) engine_->step(last_force_, h);
  state_ = engine_->read();
  StepResult r;
  r.terminated = cartpole_failed(params_, state_);
  r.reward = 1.0;
  r.applied_input = last_force_;
  return r;
}

void BulletCartPole::describe(Scene& scene) const { describe_gym_cartpole(params_, state_, last_force_, scene); }

}  // namespace cipg
