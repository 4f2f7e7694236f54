#pragma once
// The mountain car (paper Sec. V.C, eq. 33) as a Box2D 2.4.1 world: a frictionless car sliding on a
// static hill under gravity, pushed by its engine, stopped by a wall at the left bound.
//
// Model units (position x, velocity v per control step) map to metres and seconds by
//   X = s x  (s = metres_per_unit),   t = tau k  (k control steps of tau seconds each).
// The hill is Y = s A sin(f x) (A = hill_amplitude in model units, f = hill_frequency). A bead on
// that wire obeys, in model units and steps,
//   (1 + h'^2) x_dd + h' h'' x_d^2 = -g h' + u,   h' = A f cos(f x),  g = gravity tau^2 / s,
// whose small-slope limit x_dd = -g A f cos(f x) + u is eq. 33's right-hand side when
//   g A f = gravity_term  <=>  tau = sqrt(gravity_term s / (gravity A f))   (0.583 s by default),
// and u = thrust_gain a (a in {-1, 0, 1}). Nothing computes eq. 33: Box2D's gravity, its contact
// with the hill and the wall, and the engine's impulse move the car. Eq. 33 is a kick-drift map
// (v gains the step's acceleration, then x moves by the new v), so the backend keeps that timing:
//   - the engine acts as one horizontal impulse of thrust_gain per step at the step's start
//     (`thrust_mode = impulse`; `force` spreads the same impulse over the step instead);
//   - the reported v is the car's horizontal displacement over the last step (eq. 33: x' = x + v'),
//     0 when the step ends against the wall (eq. 33's wall rule); set_state(x, v) places the car on
//     the hill at x moving along it with horizontal velocity v plus the half step of gravity that
//     displacement semantics implies (docs/physics.md).
// The car is a fixed-rotation circle (no rolling inertia) with friction 0 and restitution 0 on the
// hill's surface, the curve that keeps the circle's centre exactly on Y = s A sin(f x). That surface
// enters Box2D as one one-sided edge tangent to it under the car, re-laid before every Box2D step
// (a step's contacts are computed once, at its start, from the shapes then within reach), or as a
// chain of edges (hill_shape = chain: piecewise-constant slope, 25 broadphase contacts). The speed
// limit |v| <= max_speed of eq. 33 is a governor that scales the car's velocity down when its
// horizontal speed exceeds max_speed per step; reported v is clipped to it as in eq. 33.
// Goal (x >= goal_position: terminal, reward 1), bounds, observation, start and training
// distributions are the car's rules (MountainCarRules, envs/mountain_car/mountain_car.h).
// Engine types stay inside envs/box2d/mountain_car.cc.

#include <memory>
#include <string>

#include "envs/mountain_car/mountain_car.h"

namespace cipg {

/// Parameters of the Box2D car: the analytic car's (same names, units and defaults) plus the world's scale.
struct Box2DMountainCarParams : MountainCarParams {
  double metres_per_unit = 20.0;  ///< s: metres per model unit; the track is 34 m, the car 0.2 m [choice]
  double hill_amplitude = 0.005;  ///< A: hill amplitude in model units (0.1 m); slopes stay below A f = 0.015 [choice]
  double gravity = 9.8;           ///< m/s^2; the step duration tau (0.583 s) follows from it [choice]
  double car_radius = 0.1;        ///< m: radius of the car's circle [choice]
  /// How the hill enters the world [choice, docs/physics.md]: "tangent", one edge tangent to the hill's
  /// surface under the car, re-laid before every Box2D step (exact slope at each step, one contact);
  /// "chain", a chain of terrain_segments edges (piecewise-constant slope; the model before 2026-12-17,
  /// with substeps = 4).
  std::string hill_shape = "tangent";
  int terrain_segments = 800;     ///< edges of the chain shape when hill_shape = chain (4.75 cm each) [choice]
  /// Box2D steps per control step [the coarsest Box2D's translation bound allows at this scale; its
  /// residual against the exact bead is the same from 2 to 16, docs/physics.md]
  int substeps = 2;
  /// Box2D velocity iterations per Box2D step [choice]: the car has one touching contact on the smooth
  /// chain (two at the wall), which converges in one or two; 1 to 8 give the same parity residuals to
  /// three digits, and Box2D's recommended 8 costs about 35% more per step.
  int velocity_iterations = 2;
  int position_iterations = 3;    ///< Box2D position iterations per Box2D step [Box2D's recommendation]
  std::string thrust_mode = "impulse";  ///< "impulse" at the step's start (eq. 33's timing) or "force" over the step

  /// Registers the fields (the analytic car's, then the world's) for listing, validation and assignment.
  void bind(ParamList& p);
  /// Seconds per control step tau = sqrt(gravity_term s / (gravity A f)).
  double seconds_per_step() const;
};

/// How the mountain car advances in Box2D: the world of the file comment, one control step of
/// `substeps` Box2D steps per advance (the rules are MountainCarRules').
class Box2DMountainCarDynamics {
 public:
  using Params = Box2DMountainCarParams;
  static constexpr const char* kBackend = "box2d";
  /// Builds the Box2D world (hill, wall, car); throws InputError on invalid parameters.
  explicit Box2DMountainCarDynamics(const Params& p);
  ~Box2DMountainCarDynamics();
  Box2DMountainCarDynamics(const Box2DMountainCarDynamics&) = delete;
  Box2DMountainCarDynamics& operator=(const Box2DMountainCarDynamics&) = delete;
  /// Places the car on the hill at x moving along it with the velocity that reports v (see the file comment).
  void write(const Params& p, const MountainCarState& s);
  /// One control step under thrust a in {-1, 0, 1}: the car's new position and displacement (v).
  MountainCarState advance(const Params& p, const MountainCarState& s, double thrust);
  /// Box2D steps since construction after which the car touched neither the hill nor the wall (a diagnostic).
  long airborne_substeps() const;

  /// The Box2D world (forward-declared so that no Box2D type leaves the .cc file).
  class World;

 private:
  std::unique_ptr<World> world_;
};

/// The mountain car simulated by Box2D (see the file comment).
using Box2DMountainCar = ModelEnvironment<MountainCarRules, Box2DMountainCarDynamics>;

/// Registers (mountain_car, box2d) beside the car's other backends (register_box2d_environments() calls it).
void register_box2d_mountain_car();

}  // namespace cipg
