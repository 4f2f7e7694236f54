#include "envs/registry.h"

#include <algorithm>
#include <stdexcept>

#include "core/error.h"
#include "envs/acrobot.h"
#include "envs/box2d_mountain_car.h"
#include "envs/bullet_acrobot.h"
#include "envs/bullet_cartpole.h"
#include "envs/bullet_pendulum.h"
#include "envs/cartpole.h"
#include "envs/chain_walk.h"
#include "envs/mountain_car.h"
#include "envs/pendulum.h"

namespace cipg {
namespace {

std::deque<EnvironmentEntry> build_registry() {
  std::deque<EnvironmentEntry> r;
  r.push_back(environment_entry<ChainParams, ChainWalk>("chain", "analytic",
                                                 "20-state chain walk (Lagoudakis & Parr), exact tabular model",
                                                 {{"success_probability", "1"}}));
  r.push_back(environment_entry<PendulumParams, Pendulum>("pendulum", "analytic",
                                                   "inverted pendulum on a cart, eq. 31 integrated with RK4",
                                                   {{"noise_amplitude", "0"}}));
  r.push_back(environment_entry<BulletPendulumParams, BulletPendulum>(
      "pendulum", "bullet", "the same cart-pole simulated by Bullet 3.24 (double precision, btMultiBody)",
      {{"noise_amplitude", "0"}}));
  r.push_back(environment_entry<MountainCarParams, MountainCar>("mountain_car", "analytic", "mountain car, eq. 33", {}));
  r.push_back(environment_entry<Box2DMountainCarParams, Box2DMountainCar>(
      "mountain_car", "box2d", "the same car sliding on a hill simulated by Box2D 2.4.1", {}));
  r.push_back(environment_entry<CartPoleParams, CartPole>("cartpole", "analytic",
                                                          "Gymnasium CartPole-v1 (Euler, tau 0.02 s, 500 steps)", {}));
  r.push_back(environment_entry<BulletCartPoleParams, BulletCartPole>(
      "cartpole", "bullet", "CartPole-v1's cart and pole simulated by Bullet 3.24 (btMultiBody)", {}));
  r.push_back(environment_entry<AcrobotParams, Acrobot>("acrobot", "analytic",
                                                        "Gymnasium Acrobot-v1 (book dynamics, one RK4 step of 0.2 s)",
                                                        {{"torque_noise", "0"}}));
  r.push_back(environment_entry<BulletAcrobotParams, BulletAcrobot>(
      "acrobot", "bullet", "Acrobot-v1's two links simulated by Bullet 3.24 (btMultiBody)", {{"torque_noise", "0"}}));
  // scheduler cost of one step relative to an analytic one: an engine step costs about 20, the
  // Bullet acrobot's 35 substeps (78 us a step) about 400
  for (auto& e : r) e.sample_cost = e.backend == "analytic" ? 0 : e.id == "acrobot" ? 400 : 20;
  return r;
}

std::deque<EnvironmentEntry>& registry() {
  static std::deque<EnvironmentEntry> entries = build_registry();
  return entries;
}

}  // namespace

const std::deque<EnvironmentEntry>& environment_registry() { return registry(); }

void register_environment(EnvironmentEntry entry) {
  if (entry.id.empty() || entry.backend.empty() || !entry.make || !entry.params || !entry.resolve)
    throw std::invalid_argument("register_environment: an id, a backend, make, params and resolve are required");
  for (const auto& e : registry())
    if (e.id == entry.id && e.backend == entry.backend)
      throw std::invalid_argument("register_environment: '" + entry.id + "' (" + entry.backend +
                                  ") is already registered");
  registry().push_back(std::move(entry));
}

std::vector<std::string> environment_ids() {
  std::vector<std::string> ids;
  for (const auto& e : environment_registry())
    if (std::find(ids.begin(), ids.end(), e.id) == ids.end()) ids.push_back(e.id);
  return ids;
}

std::vector<std::string> environment_backends(std::string_view id) {
  std::vector<std::string> backends;
  for (const auto& e : environment_registry())
    if (e.id == id) backends.push_back(e.backend);
  return backends;
}

const EnvironmentEntry& find_environment(std::string_view id, std::string_view backend) {
  const auto backends = environment_backends(id);
  if (backends.empty())
    throw InputError("unknown environment '" + std::string(id) + "'; valid environments: " + join_names(environment_ids()));
  for (const auto& e : environment_registry())
    if (e.id == id && e.backend == backend) return e;
  throw InputError("environment '" + std::string(id) + "' has no backend '" + std::string(backend) +
                   "'; valid backends: " + join_names(backends));
}

std::unique_ptr<Environment> make_environment(std::string_view id, std::string_view backend, const ParamMap& params) {
  auto env = find_environment(id, backend).make(params);
  if (env->spec().state.dim() > 16) throw std::logic_error("environment state dimension above 16");
  return env;
}

}  // namespace cipg
