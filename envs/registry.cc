#include "envs/registry.h"

#include <algorithm>

#include "core/error.h"
#include "envs/box2d_mountain_car.h"
#include "envs/bullet_pendulum.h"
#include "envs/chain_walk.h"
#include "envs/mountain_car.h"
#include "envs/pendulum.h"

namespace cipg {
namespace {

template <class Params, class Env>
EnvironmentEntry make_entry(std::string id, std::string backend, std::string summary, ParamMap noise_off) {
  EnvironmentEntry e;
  e.noise_off = std::move(noise_off);
  e.id = id;
  e.backend = backend;
  e.summary = std::move(summary);
  e.make = [id, backend](const ParamMap& values) -> std::unique_ptr<Environment> {
    return std::make_unique<Env>(make_params<Params>(values, id + " (" + backend + ")"));
  };
  e.resolve = [id, backend](const ParamMap& values) {
    Params params = make_params<Params>(values, id + " (" + backend + ")");
    ParamList list;
    params.bind(list);
    return list.ordered_values();
  };
  e.params = [] {
    Params defaults;
    ParamList list;
    defaults.bind(list);
    return list.specs();
  };
  return e;
}

std::vector<EnvironmentEntry> build_registry() {
  std::vector<EnvironmentEntry> r;
  r.push_back(make_entry<ChainParams, ChainWalk>("chain", "analytic",
                                                 "20-state chain walk (Lagoudakis & Parr), exact tabular model",
                                                 {{"success_probability", "1"}}));
  r.push_back(make_entry<PendulumParams, Pendulum>("pendulum", "analytic",
                                                   "inverted pendulum on a cart, eq. 31 integrated with RK4",
                                                   {{"noise_amplitude", "0"}}));
  r.push_back(make_entry<BulletPendulumParams, BulletPendulum>(
      "pendulum", "bullet", "the same cart-pole simulated by Bullet 3.24 (double precision, btMultiBody)",
      {{"noise_amplitude", "0"}}));
  r.push_back(make_entry<MountainCarParams, MountainCar>("mountain_car", "analytic", "mountain car, eq. 33", {}));
  r.push_back(make_entry<Box2DMountainCarParams, Box2DMountainCar>(
      "mountain_car", "box2d", "the same car sliding on a hill simulated by Box2D 2.4.1", {}));
  return r;
}

}  // namespace

const std::vector<EnvironmentEntry>& environment_registry() {
  static const std::vector<EnvironmentEntry> registry = build_registry();
  return registry;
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
