#include "envs/box2d/registry.h"

#include <utility>

#include "envs/box2d/mountain_car.h"
#include "envs/registry.h"

namespace cipg {

void register_box2d_environments() {
  for (const auto& e : environment_registry())
    if (e.id == "mountain_car" && e.backend == "box2d") return;  // already registered
  auto car = environment_entry<Box2DMountainCarParams, Box2DMountainCar>(
      "mountain_car", "box2d", "the same car sliding on a hill simulated by Box2D 2.4.1", {});
  car.sample_cost = 20;  // an engine step costs about 20 analytic ones (the scheduler's estimate)
  register_environment_beside_its_id(std::move(car));
}

}  // namespace cipg
