#include "envs/bullet/acrobot.h"

#include "core/error.h"
#include "core/interrupt.h"
#include "envs/bullet/engines.h"

namespace cipg {

namespace {

constexpr double kPi = 3.141592653589793;

EnvSpec bullet_acrobot_spec(const BulletAcrobotParams& p) {
  require_input(p.dynamics == AcrobotDynamics::kBook,
                "acrobot (bullet): dynamics must be 'book', the equations of motion of the physical two-link "
                "system that Bullet simulates ('nips' drops a Coriolis term and is no physical system)");
  return acrobot_spec(p, "bullet");
}

}  // namespace

void BulletAcrobotParams::bind(ParamList& p) {
  AcrobotParams::bind(p);
  p.integer("substeps", substeps, "", "Bullet fixed steps (semi-implicit Euler) per control step", {1, 1000000});
}

BulletAcrobot::BulletAcrobot(const BulletAcrobotParams& params)
    : params_(params), spec_(bullet_acrobot_spec(params)), engine_(std::make_unique<bullet::AcrobotEngine>(params)) {
  engine_->write(state_);
}

BulletAcrobot::~BulletAcrobot() = default;

void BulletAcrobot::get_state(std::span<double> state) const { write_acrobot_state(state_, state); }

void BulletAcrobot::observe(std::span<double> observation) const { write_acrobot_observation(state_, observation); }

void BulletAcrobot::write_state(std::span<const double> state) {
  state_ = read_acrobot_state(state);
  engine_->write(state_);
  last_torque_ = 0;
}

void BulletAcrobot::sample_state(Rng& rng, std::span<double> state) const { acrobot_sample_state(params_, rng, state); }

void BulletAcrobot::sample_start_state(Rng& rng, std::span<double> state) const {
  acrobot_start_state(params_, rng, state);
}

StepResult BulletAcrobot::advance(int action) {
  last_torque_ = acrobot_torque(params_, action, rng());
  const double h = params_.dt / params_.substeps;
  for (int i = 0; i < params_.substeps && !substep_interrupted(i); ++i) engine_->step(last_torque_, h);
  // Gymnasium's post-step map on Bullet's joint coordinates, written back so that Bullet continues
  // from exactly the reported state (the wrap moves an angle by whole turns only)
  state_ = engine_->read();
  state_.theta1 = wrap_angle(state_.theta1, -kPi, kPi);
  state_.theta2 = wrap_angle(state_.theta2, -kPi, kPi);
  state_.dtheta1 = bound(state_.dtheta1, -params_.max_vel_1, params_.max_vel_1);
  state_.dtheta2 = bound(state_.dtheta2, -params_.max_vel_2, params_.max_vel_2);
  engine_->write(state_);
  StepResult r;
  r.terminated = acrobot_terminal(params_, state_);
  r.reward = r.terminated ? 0.0 : -1.0;
  r.applied_input = last_torque_;
  return r;
}

void BulletAcrobot::describe(Scene& scene) const { describe_acrobot(params_, state_, last_torque_, scene); }

}  // namespace cipg
