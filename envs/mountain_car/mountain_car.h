#pragma once
// The mountain car (paper Sec. V.C, eq. 33; Sutton & Barto), the analytic reference model:
//   v' = clip(v + thrust_gain * a - gravity_term * cos(hill_frequency * x), -v_max, v_max)
//   x' = clip(x + v', x_min, x_goal);   v' = 0 when x' = x_min (the left wall)
// a in {-1, 0, +1}; reward 1 and termination on reaching x' >= x_goal, else 0.
// Physically, -gravity_term cos(3x) is gravity along a hill h(x) = (gravity_term / 3) sin(3x)
// (per unit time step squared) in the small-slope limit; envs/box2d builds that hill.

#include "core/params.h"
#include "envs/environment.h"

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

/// EnvSpec of a mountain-car backend: state = observation = (x, v).
EnvSpec mountain_car_spec(const MountainCarParams& p, std::string backend);
/// Training-state distribution shared by every mountain-car backend: x ~ U[x_min, x_goal), v ~ U[-v_max, v_max).
void mountain_car_sample_state(const MountainCarParams& p, Rng& rng, std::span<double> state);
/// Start-state distribution shared by every mountain-car backend.
void mountain_car_start_state(const MountainCarParams& p, Rng& rng, std::span<double> state);
/// Hill height used for drawing: h(x) = sin(3x) / 3 (x in model units); the Box2D hill has this shape.
double mountain_car_hill_height(const MountainCarParams& p, double x);
/// Draws the hill, the car at x and the goal flag (shared by every mountain-car backend).
void describe_mountain_car(const MountainCarParams& p, double x, double thrust, Scene& scene);

/// The analytic mountain car of eq. 33.
class MountainCar final : public Environment {
 public:
  explicit MountainCar(const MountainCarParams& params = {});

  const EnvSpec& spec() const override { return spec_; }
  void get_state(std::span<double> state) const override;
  void observe(std::span<double> observation) const override;
  void sample_state(Rng& rng, std::span<double> state) const override;
  void describe(Scene& scene) const override;

  /// The parameters this instance was built with.
  const MountainCarParams& params() const { return params_; }

 protected:
  void sample_start_state(Rng& rng, std::span<double> state) const override;
  void write_state(std::span<const double> state) override;
  StepResult advance(int action) override;

 private:
  MountainCarParams params_;
  EnvSpec spec_;
  double x_ = -0.5, v_ = 0;
  double last_thrust_ = 0;
};

}  // namespace cipg
