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

BulletPendulum::BulletPendulum(const BulletPendulumParams& params)
    : params_(params), spec_(pendulum_spec(params, "bullet")) {
  const bullet::CartPoleBodies bodies{params_.cart_mass, params_.pole_mass, params_.half_length, params_.gravity};
  if (params_.formulation == "multibody") {
    engine_ = bullet::make_multibody_cartpole(bodies);
  } else if (params_.formulation == "rigid_body") {
    engine_ = bullet::make_rigid_body_cartpole(bodies, params_.solver_iterations);
  } else {
    throw InputError("pendulum (bullet): formulation '" + params_.formulation +
                     "' is invalid; expected one of: multibody, rigid_body");
  }
  engine_->write(state_);
}

BulletPendulum::~BulletPendulum() = default;

void BulletPendulum::get_state(std::span<double> state) const { write_cartpole_state(state_, state); }

void BulletPendulum::observe(std::span<double> observation) const { write_cartpole_observation(state_, observation); }

void BulletPendulum::write_state(std::span<const double> state) {
  state_ = read_cartpole_state(state);
  engine_->write(state_);
  last_force_ = 0;
}

void BulletPendulum::sample_state(Rng& rng, std::span<double> state) const {
  pendulum_sample_state(params_, rng, state);
}
void BulletPendulum::sample_start_state(Rng& rng, std::span<double> state) const {
  pendulum_start_state(params_, rng, state);
}

StepResult BulletPendulum::advance(int action) {
  last_force_ = pendulum_force(params_, action, rng());
  const double h = params_.dt / params_.substeps;
  for (int i = 0; i < params_.substeps && !substep_interrupted(i); ++i) engine_->step(last_force_, h);
  state_ = engine_->read();
  StepResult r;
  r.terminated = std::fabs(state_.theta) > params_.failure_angle;
  r.reward = r.terminated ? -1.0 : 0.0;
  r.applied_input = last_force_;
  return r;
}

void BulletPendulum::describe(Scene& scene) const { describe_cartpole(params_, state_, last_force_, scene); }

}  // namespace cipg
