#pragma once
// The mountain car (paper Sec. V.C, eq. 33; Sutton & Barto): its rules, written once for every
// backend, and the analytic reference model:
//   v' = clip(v + thrust_gain * a - gravity_term * cos(hill_frequency * x), -v_max, v_max)
//   x' = clip(x + v', x_min, x_goal);   v' = 0 when x' = x_min (the left wall)
// a in {-1, 0, +1}; reward 1 and termination on reaching x' >= x_goal, else 0.
// Physically, -gravity_term cos(3x) is gravity along a hill h(x) = (gravity_term / 3) sin(3x)
// (per unit time step squared) in the small-slope limit; envs/box2d builds that hill.

#include <span>
#include <string>
#include <vector>

#include "core/params.h"
#include "envs/environment.h"
#include "envs/model.h"

namespace cipg {

/// Parameters of the mountain car; defaults reproduce the paper and Sutton & Barto.
struct MountainCarParams {
  double thrust_gain = 0.001;   ///< velocity gain per step of full throttle [paper]
  double gravity_term = 0.0025; ///< coefficient of -cos(3x) [paper]
  double hill_frequency = 3.0;  ///< the 3 of cos(3x) [paper]
  double min_position = -1.2;   ///< left wall [paper]
  double goal_position = 0.5;   ///< goal and right bound [paper]
  double max_speed = 0.07;      ///< |v| bound [paper]
  double start_low = -0.6;      ///< start x ~ U[start_low, start_high], v = 0 [choice: Gymnasium]
  double start_high = -0.4;
  int max_episode_steps = 5000; ///< evaluation horizon [paper]

  /// Registers the fields for listing, validation and assignment.
  void bind(ParamList& p);
};

/// Mountain-car state in the order of EnvSpec::state: position x (units) and velocity v (units per step).
struct MountainCarState {
  double x = -0.5, v = 0;
};

/// Hill height used for drawing: h(x) = sin(3x) / 3 (x in model units); the Box2D hill has this shape.
double mountain_car_hill_height(const MountainCarParams& p, double x);
/// Draws the hill, the car at x and the goal flag (shared by every mountain-car backend).
void describe_mountain_car(const MountainCarParams& p, double x, double thrust, Scene& scene);

/// The mountain car's rules, shared by every backend and its SIMD batch (envs/model.h).
struct MountainCarRules {
  using Params = MountainCarParams;
  using State = MountainCarState;
  /// State = observation = (x, v), actions reverse, coast, forward; validates `p`.
  static EnvSpec spec(const Params& p, std::string backend);
  /// x ~ U[start_low, start_high], v = 0.
  static void start_state(const Params& p, Rng& rng, std::span<double> state);
  /// x ~ U[x_min, x_goal), v ~ U[-v_max, v_max).
  static void sample_state(const Params& p, Rng& rng, std::span<double> state);
  /// Thrust a = action - 1 in {-1, 0, 1}.
  static double input(const Params&, int action, Rng&) { return action - 1.0; }
  static State read(std::span<const double> state) { return {state[0], state[1]}; }
  static void write(const State& s, std::span<double> state) {
    state[0] = s.x;
    state[1] = s.v;
  }
  static void observe(const Params&, const State& s, std::span<double> o) { write(s, o); }
  /// The goal reached: x >= x_goal.
  static bool terminal(const Params& p, const State& s) { return s.x >= p.goal_position; }
  /// 1 at the goal, 0 otherwise.
  static double reward(const Params&, bool terminated) { return terminated ? 1.0 : 0.0; }
  static void describe(const Params& p, const State& s, double thrust, Scene& scene) {
    describe_mountain_car(p, s.x, thrust, scene);
  }
};

/// The analytic dynamics of eq. 33.
struct MountainCarEq33 {
  using Params = MountainCarParams;
  static constexpr const char* kBackend = "analytic";
  explicit MountainCarEq33(const Params&) {}
  void write(const Params&, const MountainCarState&) {}
  /// Velocity first (from the current position), then position with the new velocity; the left wall stops the car.
  MountainCarState advance(const Params& p, const MountainCarState& s, double thrust) const;
};

/// The analytic mountain car of eq. 33.
using MountainCar = ModelEnvironment<MountainCarRules, MountainCarEq33>;

/// One SIMD step of eq. 33 over the state rows (x, v) under the thrusts (envs/simd_batch.h).
void mountain_car_batch_step(const MountainCarParams& p, double* const* rows, const double* thrust, double* done,
                             int count);
/// Appends the analytic mountain car's registry entry (with its SIMD batch) to `entries` (envs/registry.cc).
void register_mountain_car(std::vector<EnvironmentEntry>& entries);

}  // namespace cipg
