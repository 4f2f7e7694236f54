#include "envs/mountain_car/gym_mountain_car.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "envs/mountain_car/mountain_car.h"

namespace cipg {

void GymMountainCarParams::bind(ParamList& p) {
  p.real("force", force, "1/step^2", "velocity change per step of full throttle", {0, 1});
  p.real("gravity", gravity, "1/step^2", "coefficient of -cos(3x)", {0, 1});
  p.real("min_position", min_position, "unit", "left wall", {-100, 100});
  p.real("max_position", max_position, "unit", "right bound", {-100, 100});
  p.real("goal_position", goal_position, "unit", "goal position", {-100, 100});
  p.real("goal_velocity", goal_velocity, "unit/step", "least speed at the goal", {-100, 100});
  p.real("max_speed", max_speed, "unit/step", "speed bound", {1e-9, 100});
  p.real("start_low", start_low, "unit", "start position lower bound", {-100, 100});
  p.real("start_high", start_high, "unit", "start position upper bound", {-100, 100});
  p.integer("max_episode_steps", max_episode_steps, "steps", "truncation limit of an episode", {1, 100000000});
}

namespace {

EnvSpec gym_mountain_car_spec(const GymMountainCarParams& p) {
  require_input(p.min_position < p.goal_position && p.goal_position <= p.max_position,
                "gym_mountain_car: need min_position < goal_position <= max_position");
  require_input(p.min_position <= p.start_low && p.start_low <= p.start_high && p.start_high < p.goal_position,
                "gym_mountain_car: need min_position <= start_low <= start_high < goal_position");
  EnvSpec s;
  s.id = "gym_mountain_car";
  s.backend = "analytic";
  s.state = {{"x", "v"}, {"unit", "unit/step"}, {p.min_position, -p.max_speed}, {p.max_position, p.max_speed}};
  s.observation = s.state;
  s.action_names = {"reverse", "coast", "forward"};
  s.input_name = "thrust";
  s.input_unit = "";
  s.max_episode_steps = p.max_episode_steps;
  s.goal = EnvSpec::Goal::kReach;
  return s;
}

// The drawing of the paper's car (same hill, flag at the goal), with this car's bounds.
MountainCarParams drawing_params(const GymMountainCarParams& p) {
  MountainCarParams d;
  d.min_position = p.min_position;
  d.goal_position = p.goal_position;
  return d;
}

}  // namespace

GymMountainCar::GymMountainCar(const GymMountainCarParams& params)
    : params_(params), spec_(gym_mountain_car_spec(params)) {}

void GymMountainCar::get_state(std::span<double> state) const {
  state[0] = x_;
  state[1] = v_;
}

void GymMountainCar::observe(std::span<double> observation) const {
  observation[0] = x_;
  observation[1] = v_;
}

void GymMountainCar::write_state(std::span<const double> state) {
  x_ = state[0];
  v_ = state[1];
  last_thrust_ = 0;
}

void GymMountainCar::sample_state(Rng& rng, std::span<double> state) const {
  state[0] = rng.uniform(params_.min_position, params_.goal_position);
  state[1] = rng.uniform(-params_.max_speed, params_.max_speed);
}

void GymMountainCar::sample_start_state(Rng& rng, std::span<double> state) const {
  state[0] = rng.uniform(params_.start_low, params_.start_high);
  state[1] = 0;
}

StepResult GymMountainCar::advance(int action) {
  const GymMountainCarParams& p = params_;
  last_thrust_ = action - 1.0;
  // Gymnasium's order: velocity += (action - 1) * force + cos(3 * position) * (-gravity)
  v_ = v_ + (last_thrust_ * p.force + std::cos(3 * x_) * (-p.gravity));
  v_ = std::clamp(v_, -p.max_speed, p.max_speed);
  x_ = std::clamp(x_ + v_, p.min_position, p.max_position);
  if (x_ == p.min_position && v_ < 0) v_ = 0;
  StepResult r;
  r.terminated = x_ >= p.goal_position && v_ >= p.goal_velocity;
  r.reward = -1.0;
  r.applied_input = last_thrust_;
  return r;
}

void GymMountainCar::describe(Scene& scene) const {
  describe_mountain_car(drawing_params(params_), x_, last_thrust_, scene);
}

}  // namespace cipg
