#include "envs/bullet/registry.h"

#include <utility>

#include "envs/bullet/acrobot.h"
#include "envs/bullet/cartpole.h"
#include "envs/bullet/pendulum.h"
#include "envs/registry.h"

namespace cipg {

void register_bullet_environments() {
  for (const auto& e : environment_registry())
    if (e.id == "pendulum" && e.backend == "bullet") return;  // already registered
  // scheduler cost of one step relative to an analytic one: an engine step costs about 20, the
  // Bullet acrobot's 35 substeps (78 us a step) about 400
  auto pendulum = environment_entry<BulletPendulumParams, BulletPendulum>(
      "pendulum", "bullet", "the same cart-pole simulated by Bullet 3.24 (double precision, btMultiBody)",
      {{"noise_amplitude", "0"}});
  pendulum.sample_cost = 20;
  register_environment_beside_its_id(std::move(pendulum));
  auto cartpole = environment_entry<BulletCartPoleParams, BulletCartPole>(
      "cartpole", "bullet", "CartPole-v1's cart and pole simulated by Bullet 3.24 (btMultiBody)", {});
  cartpole.sample_cost = 20;
  register_environment_beside_its_id(std::move(cartpole));
  auto acrobot = environment_entry<BulletAcrobotParams, BulletAcrobot>(
      "acrobot", "bullet", "Acrobot-v1's two links simulated by Bullet 3.24 (btMultiBody)", {{"torque_noise", "0"}});
  acrobot.sample_cost = 400;
  register_environment_beside_its_id(std::move(acrobot));
}

}  // namespace cipg
