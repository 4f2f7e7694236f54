#pragma once
// Gymnasium's Acrobot-v1 (Sutton 1996; Sutton & Barto): its rules, written once for every backend,
// and the analytic reference model.
//
// Two links hang from a fixed pivot; theta1 is the first link's angle from straight down, theta2
// the second link's angle relative to the first, and a torque of -tau, 0 or +tau acts on the joint
// between them. With link masses m1, m2, lengths l1, centre-of-mass distances lc1, lc2 and
// moments of inertia I1, I2 about the centres of mass, the "book" equations of motion are
//   d1   = m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos th2) + I1 + I2
//   d2   = m2 (lc2^2 + l1 lc2 cos th2) + I2
//   phi2 = m2 lc2 g cos(th1 + th2 - pi/2)
//   phi1 = -m2 l1 lc2 th2'^2 sin th2 - 2 m2 l1 lc2 th2' th1' sin th2 + (m1 lc1 + m2 l1) g cos(th1 - pi/2) + phi2
//   th2'' = (tau + d2/d1 phi1 - m2 l1 lc2 th1'^2 sin th2 - phi2) / (m2 lc2^2 + I2 - d2^2/d1)
//   th1'' = -(d2 th2'' + phi1) / d1
// (the "nips" variant drops the th1'^2 term). One control step is ONE classical RK4 step of size
// dt with the torque held, then both angles are wrapped into [-pi, pi] and the rates clipped to
// +-max_vel, all in Gymnasium's floating-point operation order so that the two agree to the last
// bit. Terminal when the tip is above the goal height, -cos th1 - cos(th1 + th2) > goal_height
// (Gymnasium's test, in link lengths); reward -1 per step, 0 on the terminal step.
// State (theta1, theta2, dtheta1, dtheta2); observation (cos th1, sin th1, cos th2, sin th2,
// dtheta1, dtheta2), Gymnasium's.

#include <span>
#include <string>
#include <vector>

#include "core/params.h"
#include "envs/environment.h"
#include "envs/model.h"

namespace cipg {

/// Equations of motion of the acrobot (Gymnasium's book_or_nips).
enum class AcrobotDynamics { kBook, kNips };

/// Parameters of Gymnasium's acrobot; defaults reproduce Acrobot-v1.
struct AcrobotParams {
  double dt = 0.2;                ///< s per control step, one RK4 step [Gymnasium dt]
  double link_length_1 = 1.0;     ///< l1, m [Gymnasium LINK_LENGTH_1]
  double link_length_2 = 1.0;     ///< l2, m: drawing only, the dynamics use lc2 [Gymnasium LINK_LENGTH_2]
  double link_mass_1 = 1.0;       ///< m1, kg [Gymnasium LINK_MASS_1]
  double link_mass_2 = 1.0;       ///< m2, kg [Gymnasium LINK_MASS_2]
  double link_com_1 = 0.5;        ///< lc1, m: pivot to the first link's centre of mass [Gymnasium LINK_COM_POS_1]
  double link_com_2 = 0.5;        ///< lc2, m: joint to the second link's centre of mass [Gymnasium LINK_COM_POS_2]
  double link_moi_1 = 1.0;        ///< I1, kg m^2 about the centre of mass [Gymnasium LINK_MOI]
  double link_moi_2 = 1.0;        ///< I2, kg m^2 about the centre of mass [Gymnasium LINK_MOI]
  double gravity = 9.8;           ///< m/s^2 [Gymnasium]
  double max_vel_1 = 4 * 3.141592653589793;  ///< rad/s: dtheta1 is clipped to +-it [Gymnasium MAX_VEL_1]
  double max_vel_2 = 9 * 3.141592653589793;  ///< rad/s: dtheta2 is clipped to +-it [Gymnasium MAX_VEL_2]
  double torque_magnitude = 1.0;  ///< N m: actions apply -tau, 0, +tau [Gymnasium AVAIL_TORQUE]
  double torque_noise = 0.0;      ///< N m: uniform torque noise in [-a, a]; 0 is off [Gymnasium torque_noise_max]
  AcrobotDynamics dynamics = AcrobotDynamics::kBook;  ///< [Gymnasium book_or_nips "book"]
  double goal_height = 1.0;       ///< terminal when -cos th1 - cos(th1 + th2) exceeds it [Gymnasium]
  double start_range = 0.1;       ///< every start component ~ U[-r, r] [Gymnasium]
  double sample_angle_1_range = 3.141592653589793;     ///< training theta1 ~ U[-r, r] rad [choice]
  double sample_angle_2_range = 3.141592653589793;     ///< training theta2 ~ U[-r, r] rad [choice]
  double sample_rate_1_range = 3.141592653589793;      ///< training dtheta1 ~ U[-r, r] rad/s [choice]
  double sample_rate_2_range = 2 * 3.141592653589793;  ///< training dtheta2 ~ U[-r, r] rad/s [choice]
  int max_episode_steps = 500;    ///< truncation limit [Gymnasium Acrobot-v1]

  /// Registers the fields for listing, validation and assignment.
  void bind(ParamList& p);
};

/// Acrobot state in the order of EnvSpec::state; also the layout of its time derivative.
struct AcrobotState {
  double theta1 = 0, theta2 = 0, dtheta1 = 0, dtheta2 = 0;
};

/// Gymnasium's `wrap`: shifts x by whole periods (high - low) until low <= x <= high.
double wrap_angle(double x, double low, double high);
/// Gymnasium's `bound`: clips x to [low, high] as min(max(x, low), high).
double bound(double x, double low, double high);

/// Time derivative (dtheta1, dtheta2, ddtheta1, ddtheta2) of `s` under joint torque `torque` (N m).
AcrobotState acrobot_derivative(const AcrobotParams& p, const AcrobotState& s, double torque);
/// One classical RK4 step of size p.dt under a held torque, without wrapping or clipping.
AcrobotState acrobot_rk4(const AcrobotParams& p, const AcrobotState& s, double torque);
/// One control step: the RK4 step, then the angles wrapped into [-pi, pi] and the rates clipped.
AcrobotState acrobot_step(const AcrobotParams& p, const AcrobotState& s, double torque);
/// True when the tip is above the goal height (Gymnasium's terminal test).
bool acrobot_terminal(const AcrobotParams& p, const AcrobotState& s);
/// Total mechanical energy (J) of the model, potential zero at the pivot; conserved under zero torque.
double acrobot_energy(const AcrobotParams& p, const AcrobotState& s);
/// Joint torque (N m) of action 0, 1, 2 (-tau, 0, +tau) plus noise drawn from `rng` when torque_noise > 0.
double acrobot_torque(const AcrobotParams& p, int action, Rng& rng);

/// Writes `s` as a state array (theta1, theta2, dtheta1, dtheta2).
void write_acrobot_state(const AcrobotState& s, std::span<double> state);
/// Reads a state array (theta1, theta2, dtheta1, dtheta2).
AcrobotState read_acrobot_state(std::span<const double> state);
/// Writes Gymnasium's observation (cos th1, sin th1, cos th2, sin th2, dtheta1, dtheta2) of `s`.
void write_acrobot_observation(const AcrobotState& s, std::span<double> observation);

/// Draws the two links, the joints, the goal height and the torque (shared by every acrobot backend).
void describe_acrobot(const AcrobotParams& p, const AcrobotState& s, double torque, Scene& scene);

/// Gymnasium's acrobot rules, shared by every backend (envs/model.h).
struct AcrobotRules {
  using Params = AcrobotParams;
  using State = AcrobotState;
  /// The state box and Gymnasium's 6-component observation, three torques; validates `p`.
  static EnvSpec spec(const Params& p, std::string backend);
  /// Every component ~ U[-start_range, start_range].
  static void start_state(const Params& p, Rng& rng, std::span<double> state);
  /// Angles and rates ~ U[-r, r] per component.
  static void sample_state(const Params& p, Rng& rng, std::span<double> state);
  /// Joint torque (N m) of action 0, 1, 2 (-tau, 0, +tau) plus noise drawn from `rng` when torque_noise > 0.
  static double input(const Params& p, int action, Rng& rng) { return acrobot_torque(p, action, rng); }
  static State read(std::span<const double> state) { return read_acrobot_state(state); }
  static void write(const State& s, std::span<double> state) { write_acrobot_state(s, state); }
  static void observe(const Params&, const State& s, std::span<double> o) { write_acrobot_observation(s, o); }
  /// Gymnasium's map after every step, on every backend: both angles wrapped into [-pi, pi], the rates clipped.
  static void post_step(const Params& p, State& s);
  /// The tip above the goal height.
  static bool terminal(const Params& p, const State& s) { return acrobot_terminal(p, s); }
  /// -1 per step, 0 on the terminal step.
  static double reward(const Params&, bool terminated) { return terminated ? 0.0 : -1.0; }
  static void describe(const Params& p, const State& s, double torque, Scene& scene) {
    describe_acrobot(p, s, torque, scene);
  }
};

/// The analytic dynamics: one classical RK4 step of size dt with the torque held.
struct AcrobotRk4 {
  using Params = AcrobotParams;
  static constexpr const char* kBackend = "analytic";
  explicit AcrobotRk4(const Params&) {}
  void write(const Params&, const AcrobotState&) {}
  AcrobotState advance(const Params& p, const AcrobotState& s, double torque) const { return acrobot_rk4(p, s, torque); }
};

/// The analytic Gymnasium acrobot.
using Acrobot = ModelEnvironment<AcrobotRules, AcrobotRk4>;

/// Appends the analytic acrobot's registry entry to `entries` (envs/registry.cc).
void register_acrobot(std::vector<EnvironmentEntry>& entries);

}  // namespace cipg
