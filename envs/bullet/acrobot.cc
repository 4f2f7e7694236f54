#include "envs/bullet/acrobot.h"

#include "core/error.h"
#include "core/interrupt.h"
#include "envs/bullet/engines.h"

namespace cipg {

EnvSpec BulletAcrobotDynamics::spec(const Params& p) {
  require_input(p.dynamics == AcrobotDynamics::kBook,
                "acrobot (bullet): dynamics must be 'book', the equations of motion of the physical two-link "
                "system that Bullet simulates ('nips' drops a Coriolis term and is no physical system)");
  return AcrobotRules::spec(p, "bullet");
}

void BulletAcrobotParams::bind(ParamList& p) {
  AcrobotParams::bind(p);
  p.integer("substeps", substeps, "", "Bullet fixed steps (semi-implicit Euler) per control step", {1, 1000000});
}

BulletAcrobotDynamics::BulletAcrobotDynamics(const Params& p) : engine_(std::make_unique<bullet::AcrobotEngine>(p)) {}

BulletAcrobotDynamics::~BulletAcrobotDynamics() = default;

void BulletAcrobotDynamics::write(const Params&, const AcrobotState& s) { engine_->write(s); }

AcrobotState BulletAcrobotDynamics::advance(const Params& p, const AcrobotState&, double torque) {
  const double h = p.dt / p.substeps;
  for (int i = 0; i < p.substeps && !substep_interrupted(i); ++i) engine_->step(torque, h);
  return engine_->read();
}

void register_bullet_acrobot() {
  EnvironmentEntry e = model_entry<AcrobotRules, BulletAcrobotDynamics>(
      "acrobot", "Acrobot-v1's two links simulated by Bullet 3.24 (btMultiBody)", {{"torque_noise", "0"}});
  e.sample_cost = 400;  // 35 substeps, 78 us a step: about 400 analytic steps (the scheduler's estimate)
  register_environment_beside_its_id(std::move(e));
}

}  // namespace cipg
