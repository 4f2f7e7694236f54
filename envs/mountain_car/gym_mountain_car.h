#pragma once
// Gymnasium's MountainCar-v0 (Moore 1990; Sutton & Barto), exactly: the paper's car of
// envs/mountain_car/mountain_car.h differs in its reward (0 and +1 at the goal, not -1 per step),
// its step limit (5000, not 200), its right bound (the goal, not 0.6), its goal test (x only,
// not x >= 0.5 and v >= goal_velocity) and its floating-point operation order. Here, with
// a in {0, 1, 2}:
//   v' = clip(v + ((a - 1) force + cos(3 x) (-gravity)), -max_speed, max_speed)
//   x' = clip(x + v', min_position, max_position);   v' = 0 when x' = min_position and v' < 0
// in Gymnasium's order of operations (cos is the C library's, as Gymnasium's math.cos), so that
// the two agree bit for bit; terminal when x' >= goal_position and v' >= goal_velocity; reward -1
// on every step, the terminal one included; start x ~ U[start_low, start_high], v = 0.

#include "core/params.h"
#include "envs/environment.h"

namespace cipg {

/// Parameters of Gymnasium's mountain car; defaults reproduce MountainCar-v0.
struct GymMountainCarParams {
  double force = 0.001;          ///< velocity change per step of full throttle [Gymnasium force]
  double gravity = 0.0025;       ///< coefficient of -cos(3x) [Gymnasium gravity]
  double min_position = -1.2;    ///< left wall [Gymnasium]
  double max_position = 0.6;     ///< right bound [Gymnasium]
  double goal_position = 0.5;    ///< goal position [Gymnasium]
  double goal_velocity = 0.0;    ///< the goal also needs v >= goal_velocity [Gymnasium goal_velocity]
  double max_speed = 0.07;       ///< |v| bound [Gymnasium]
  double start_low = -0.6;       ///< start x ~ U[start_low, start_high], v = 0 [Gymnasium]
  double start_high = -0.4;
  int max_episode_steps = 200;   ///< truncation limit [Gymnasium MountainCar-v0]

  /// Registers the fields for listing, validation and assignment.
  void bind(ParamList& p);
};

/// The mountain car of Gymnasium's MountainCar-v0.
class GymMountainCar final : public Environment {
 public:
  explicit GymMountainCar(const GymMountainCarParams& params = {});

  const EnvSpec& spec() const override { return spec_; }
  void get_state(std::span<double> state) const override;
  void observe(std::span<double> observation) const override;
  /// Training states: x ~ U[min_position, goal_position), v ~ U[-max_speed, max_speed].
  void sample_state(Rng& rng, std::span<double> state) const override;
  void describe(Scene& scene) const override;

 protected:
  void sample_start_state(Rng& rng, std::span<double> state) const override;
  void write_state(std::span<const double> state) override;
  StepResult advance(int action) override;

 private:
  GymMountainCarParams params_;
  EnvSpec spec_;
  double x_ = -0.5, v_ = 0;
  double last_thrust_ = 0;
};

}  // namespace cipg
