#include "envs/mountain_car/mountain_car.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "envs/mountain_car/gym_mountain_car.h"
#include "envs/simd_batch.h"

namespace cipg {

void MountainCarParams::bind(ParamList& p) {
  p.real("thrust_gain", thrust_gain, "1/step^2", "velocity change per step of full throttle", {0, 1});
  p.real("gravity_term", gravity_term, "1/step^2", "coefficient of -cos(hill_frequency x)", {0, 1});
  p.real("hill_frequency", hill_frequency, "1/unit", "spatial frequency of the hill", {1e-6, 100});
  p.real("min_position", min_position, "unit", "left wall", {-100, 100});
  p.real("goal_position", goal_position, "unit", "goal and right bound", {-100, 100});
  p.real("max_speed", max_speed, "unit/step", "speed bound", {1e-9, 100});
  p.real("start_low", start_low, "unit", "start position lower bound", {-100, 100});
  p.real("start_high", start_high, "unit", "start position upper bound", {-100, 100});
  p.integer("max_episode_steps", max_episode_steps, "steps", "truncation limit of an episode", {1, 100000000});
}

EnvSpec MountainCarRules::spec(const Params& p, std::string backend) {
  require_input(p.min_position < p.goal_position,
                "mountain_car: min_position must be below goal_position (got " + format_double(p.min_position) +
                    " and " + format_double(p.goal_position) + ")");
  require_input(p.min_position <= p.start_low && p.start_low <= p.start_high && p.start_high < p.goal_position,
                "mountain_car: need min_position <= start_low <= start_high < goal_position");
  EnvSpec s;
  s.id = "mountain_car";
  s.backend = std::move(backend);
  s.state = {{"x", "v"}, {"unit", "unit/step"}, {p.min_position, -p.max_speed}, {p.goal_position, p.max_speed}};
  s.observation = s.state;
  s.action_names = {"reverse", "coast", "forward"};
  s.input_name = "thrust";
  s.input_unit = "";
  s.max_episode_steps = p.max_episode_steps;
  s.goal = EnvSpec::Goal::kReach;
  return s;
}

void MountainCarRules::sample_state(const Params& p, Rng& rng, std::span<double> state) {
  state[0] = rng.uniform(p.min_position, p.goal_position);
  state[1] = rng.uniform(-p.max_speed, p.max_speed);
}

void MountainCarRules::start_state(const Params& p, Rng& rng, std::span<double> state) {
  state[0] = rng.uniform(p.start_low, p.start_high);
  state[1] = 0;
}

double mountain_car_hill_height(const MountainCarParams& p, double x) {
  return std::sin(p.hill_frequency * x) / p.hill_frequency;
}

void describe_mountain_car(const MountainCarParams& p, double x, double thrust, Scene& scene) {
  const double lo = p.min_position, hi = p.goal_position;
  const double margin = 0.08 * (hi - lo);
  scene.view_min = {lo - margin, -0.55};
  scene.view_max = {hi + margin, 0.75};
  scene.background = {0.93f, 0.96f, 1.0f, 1};
  std::vector<Vec2> curve;
  const int segments = 200;
  for (int i = 0; i <= segments; ++i) {
    const double xi = lo + (hi - lo) * i / segments;
    curve.push_back({xi, mountain_car_hill_height(p, xi)});
  }
  // the ground continues flat past both ends and far below, so any frame aspect shows no edge
  const double far = 4 * (hi - lo);
  std::vector<Vec2> ground = curve;
  ground.push_back({hi + far, curve.back().y});
  ground.push_back({hi + far, -far});
  ground.push_back({lo - far, -far});
  ground.push_back({lo - far, curve.front().y});
  scene.polygon(ground, {0.55f, 0.7f, 0.45f, 1});
  scene.polyline(curve, 0.012, {0.25f, 0.4f, 0.2f, 1}, false);
  // left wall
  scene.rect({lo - 0.015, mountain_car_hill_height(p, lo) + 0.1}, {0.015, 0.15}, 0, {0.4f, 0.3f, 0.25f, 1});
  // goal flag
  const double gy = mountain_car_hill_height(p, hi);
  scene.rect({hi, gy + 0.1}, {0.006, 0.1}, 0, {0.2f, 0.2f, 0.2f, 1});
  scene.polygon({{hi, gy + 0.2}, {hi - 0.1, gy + 0.17}, {hi, gy + 0.14}}, {0.9f, 0.75f, 0.1f, 1});
  scene.label({hi - 0.05, gy + 0.24}, "goal", 0.035, {0.2f, 0.2f, 0.2f, 1}, 0.5);
  // car: body tangent to the hill at x, lifted by half its height along the normal
  const double slope = std::cos(p.hill_frequency * x);
  const double angle = std::atan(slope);
  const Vec2 normal{-std::sin(angle), std::cos(angle)};
  const double h = mountain_car_hill_height(p, x);
  const double body_h = 0.04, body_w = 0.09, wheel = 0.018;
  const Vec2 center{x + normal.x * (wheel + body_h / 2), h + normal.y * (wheel + body_h / 2)};
  scene.rect(center, {body_w, body_h / 2}, angle, {0.8f, 0.15f, 0.15f, 1});
  for (double side : {-0.6, 0.6}) {
    const Vec2 along{std::cos(angle) * side * body_w, std::sin(angle) * side * body_w};
    scene.circle({x + along.x + normal.x * wheel, h + along.y + normal.y * wheel}, wheel, {0.1f, 0.1f, 0.1f, 1});
  }
  if (thrust != 0) {
    const Vec2 dir{std::cos(angle) * (thrust > 0 ? 1 : -1), std::sin(angle) * (thrust > 0 ? 1 : -1)};
    const Vec2 from{center.x + normal.x * 0.07, center.y + normal.y * 0.07};
    scene.arrow(from, {from.x + dir.x * 0.12, from.y + dir.y * 0.12}, 0.012, {0.15f, 0.3f, 0.8f, 1});
  }
}

MountainCarState MountainCarEq33::advance(const Params& p, const MountainCarState& s, double thrust) const {
  // eq. 33: velocity first (from the current position), then position with the new velocity
  MountainCarState n;
  n.v = std::clamp(s.v + p.thrust_gain * thrust - p.gravity_term * std::cos(p.hill_frequency * s.x), -p.max_speed,
                   p.max_speed);
  n.x = std::clamp(s.x + n.v, p.min_position, p.goal_position);
  if (n.x == p.min_position) n.v = 0;  // the left wall stops the car
  return n;
}

void register_mountain_car(std::vector<EnvironmentEntry>& entries) {
  EnvironmentEntry e = model_entry<MountainCarRules, MountainCarEq33>("mountain_car", "mountain car, eq. 33");
  e.make_batch = simd_batch<MountainCarRules, MountainCarEq33>(mountain_car_batch_step);
  e.batch_is_simd = true;
  entries.push_back(std::move(e));
  entries.push_back(environment_entry<GymMountainCarParams, GymMountainCar>(
      "gym_mountain_car", "analytic", "Gymnasium MountainCar-v0 (200 steps, reward -1 per step)", {}));
}

}  // namespace cipg
