#include "envs/acrobot/acrobot.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace cipg {

namespace {

constexpr double kPi = 3.141592653589793;

AcrobotState axpy(const AcrobotState& s, double h, const AcrobotState& d) {
  return {s.theta1 + h * d.theta1, s.theta2 + h * d.theta2, s.dtheta1 + h * d.dtheta1, s.dtheta2 + h * d.dtheta2};
}

}  // namespace

void AcrobotParams::bind(ParamList& p) {
  p.real("dt", dt, "s", "duration of one control step (one RK4 step)", {1e-6, 10});
  p.real("link_length_1", link_length_1, "m", "length l1 of the first link", {1e-6, 1e3});
  p.real("link_length_2", link_length_2, "m", "length l2 of the second link (drawing only)", {1e-6, 1e3});
  p.real("link_mass_1", link_mass_1, "kg", "mass m1 of the first link", {1e-6, 1e6});
  p.real("link_mass_2", link_mass_2, "kg", "mass m2 of the second link", {1e-6, 1e6});
  p.real("link_com_1", link_com_1, "m", "pivot to the first link's centre of mass lc1", {0, 1e3});
  p.real("link_com_2", link_com_2, "m", "joint to the second link's centre of mass lc2", {0, 1e3});
  p.real("link_moi_1", link_moi_1, "kg m^2", "first link's moment of inertia I1 about its centre of mass", {1e-6, 1e6});
  p.real("link_moi_2", link_moi_2, "kg m^2", "second link's moment of inertia I2 about its centre of mass",
         {1e-6, 1e6});
  p.real("gravity", gravity, "m/s^2", "gravitational acceleration g", {0, 100});
  p.real("max_vel_1", max_vel_1, "rad/s", "dtheta1 is clipped to [-v, v]", {1e-6, 1e4});
  p.real("max_vel_2", max_vel_2, "rad/s", "dtheta2 is clipped to [-v, v]", {1e-6, 1e4});
  p.real("torque_magnitude", torque_magnitude, "N m", "actions apply -tau, 0, +tau at the joint", {0, 1e6});
  p.real("torque_noise", torque_noise, "N m", "uniform torque noise in [-a, a]; 0 is off", {0, 1e6});
  p.enumeration("dynamics", dynamics, {"book", "nips"},
                "book: Sutton & Barto's equations; nips: the 1996 paper's, without the dtheta1^2 term");
  p.real("goal_height", goal_height, "link lengths", "terminal when -cos th1 - cos(th1 + th2) exceeds it", {-2, 2});
  p.real("start_range", start_range, "rad, rad/s", "every start component ~ U[-r, r]", {0, 3.14});
  p.real("sample_angle_1_range", sample_angle_1_range, "rad", "training theta1 ~ U[-r, r]", {0, kPi});
  p.real("sample_angle_2_range", sample_angle_2_range, "rad", "training theta2 ~ U[-r, r]", {0, kPi});
  p.real("sample_rate_1_range", sample_rate_1_range, "rad/s", "training dtheta1 ~ U[-r, r]", {0, 1e4});
  p.real("sample_rate_2_range", sample_rate_2_range, "rad/s", "training dtheta2 ~ U[-r, r]", {0, 1e4});
  p.integer("max_episode_steps", max_episode_steps, "steps", "truncation limit of an episode", {1, 100000000});
}

double wrap_angle(double x, double low, double high) {
  if (!std::isfinite(x)) return x;  // stays non-finite: the step is a fault (envs/environment.h)
  const double period = high - low;
  // Gymnasium's loop, one period at a time (bit-identical to it), for up to 16 periods ...
  for (int i = 0; i < 16 && x > high; ++i) x = x - period;
  for (int i = 0; i < 16 && x < low; ++i) x = x + period;
  if (x >= low && x <= high) return x;
  // ... and beyond, one remainder: the loop would take x / period steps, or never end once
  // x - period rounds back to x (|x| > 2^53 period)
  double r = std::fmod(x - low, period);
  if (r < 0) r += period;
  return std::clamp(low + r, low, high);
}

double bound(double x, double low, double high) { return std::min(std::max(x, low), high); }

AcrobotState acrobot_derivative(const AcrobotParams& p, const AcrobotState& s, double torque) {
  // Gymnasium's expressions term by term, each evaluated left to right as Python does
  const double m1 = p.link_mass_1, m2 = p.link_mass_2, l1 = p.link_length_1;
  const double lc1 = p.link_com_1, lc2 = p.link_com_2, i1 = p.link_moi_1, i2 = p.link_moi_2, g = p.gravity;
  const double cos_t2 = std::cos(s.theta2), sin_t2 = std::sin(s.theta2);
  const double d1 = m1 * (lc1 * lc1) + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * cos_t2) + i1 + i2;
  const double d2 = m2 * (lc2 * lc2 + l1 * lc2 * cos_t2) + i2;
  const double phi2 = m2 * lc2 * g * std::cos(s.theta1 + s.theta2 - kPi / 2.0);
  const double phi1 = -m2 * l1 * lc2 * (s.dtheta2 * s.dtheta2) * sin_t2 -
                      2 * m2 * l1 * lc2 * s.dtheta2 * s.dtheta1 * sin_t2 +
                      (m1 * lc1 + m2 * l1) * g * std::cos(s.theta1 - kPi / 2) + phi2;
  const double denominator = m2 * (lc2 * lc2) + i2 - (d2 * d2) / d1;
  const double ddtheta2 =
      p.dynamics == AcrobotDynamics::kBook
          ? (torque + d2 / d1 * phi1 - m2 * l1 * lc2 * (s.dtheta1 * s.dtheta1) * sin_t2 - phi2) / denominator
          : (torque + d2 / d1 * phi1 - phi2) / denominator;
  const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
  return {s.dtheta1, s.dtheta2, ddtheta1, ddtheta2};
}

AcrobotState acrobot_rk4(const AcrobotParams& p, const AcrobotState& s, double torque) {
  // Gymnasium integrates over the time grid [0, dt]: h = dt - 0, half step h / 2.0, and the
  // weighted sum ((k1 + 2 k2) + 2 k3) + k4 scaled by h / 6.0
  const double h = p.dt - 0.0;
  const double h2 = h / 2.0;
  const AcrobotState k1 = acrobot_derivative(p, s, torque);
  const AcrobotState k2 = acrobot_derivative(p, axpy(s, h2, k1), torque);
  const AcrobotState k3 = acrobot_derivative(p, axpy(s, h2, k2), torque);
  const AcrobotState k4 = acrobot_derivative(p, axpy(s, h, k3), torque);
  const double w = h / 6.0;
  return {s.theta1 + w * (k1.theta1 + 2 * k2.theta1 + 2 * k3.theta1 + k4.theta1),
          s.theta2 + w * (k1.theta2 + 2 * k2.theta2 + 2 * k3.theta2 + k4.theta2),
          s.dtheta1 + w * (k1.dtheta1 + 2 * k2.dtheta1 + 2 * k3.dtheta1 + k4.dtheta1),
          s.dtheta2 + w * (k1.dtheta2 + 2 * k2.dtheta2 + 2 * k3.dtheta2 + k4.dtheta2)};
}

void AcrobotRules::post_step(const Params& p, State& s) {
  s.theta1 = wrap_angle(s.theta1, -kPi, kPi);
  s.theta2 = wrap_angle(s.theta2, -kPi, kPi);
  s.dtheta1 = bound(s.dtheta1, -p.max_vel_1, p.max_vel_1);
  s.dtheta2 = bound(s.dtheta2, -p.max_vel_2, p.max_vel_2);
}

AcrobotState acrobot_step(const AcrobotParams& p, const AcrobotState& s, double torque) {
  AcrobotState n = acrobot_rk4(p, s, torque);
  AcrobotRules::post_step(p, n);
  return n;
}

bool acrobot_terminal(const AcrobotParams& p, const AcrobotState& s) {
  return -std::cos(s.theta1) - std::cos(s.theta2 + s.theta1) > p.goal_height;
}

double acrobot_energy(const AcrobotParams& p, const AcrobotState& s) {
  const double m2 = p.link_mass_2, l1 = p.link_length_1, lc2 = p.link_com_2;
  const double c2 = std::cos(s.theta2);
  const double d11 = p.link_mass_1 * p.link_com_1 * p.link_com_1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) +
                     p.link_moi_1 + p.link_moi_2;
  const double d12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + p.link_moi_2;
  const double d22 = m2 * lc2 * lc2 + p.link_moi_2;
  const double kinetic =
      0.5 * (d11 * s.dtheta1 * s.dtheta1 + 2 * d12 * s.dtheta1 * s.dtheta2 + d22 * s.dtheta2 * s.dtheta2);
  const double potential = -(p.link_mass_1 * p.link_com_1 + m2 * l1) * p.gravity * std::cos(s.theta1) -
                           m2 * lc2 * p.gravity * std::cos(s.theta1 + s.theta2);
  return kinetic + potential;
}

double acrobot_torque(const AcrobotParams& p, int action, Rng& rng) {
  double torque = (action - 1) * p.torque_magnitude;
  if (p.torque_noise > 0) torque += rng.uniform(-p.torque_noise, p.torque_noise);
  return torque;
}

void write_acrobot_state(const AcrobotState& s, std::span<double> state) {
  state[0] = s.theta1;
  state[1] = s.theta2;
  state[2] = s.dtheta1;
  state[3] = s.dtheta2;
}

AcrobotState read_acrobot_state(std::span<const double> state) { return {state[0], state[1], state[2], state[3]}; }

void write_acrobot_observation(const AcrobotState& s, std::span<double> observation) {
  observation[0] = std::cos(s.theta1);
  observation[1] = std::sin(s.theta1);
  observation[2] = std::cos(s.theta2);
  observation[3] = std::sin(s.theta2);
  observation[4] = s.dtheta1;
  observation[5] = s.dtheta2;
}

EnvSpec AcrobotRules::spec(const Params& p, std::string backend) {
  require_input(p.sample_rate_1_range <= p.max_vel_1 && p.sample_rate_2_range <= p.max_vel_2,
                "acrobot: sample_rate_1_range and sample_rate_2_range must not exceed max_vel_1 and max_vel_2");
  require_input(p.start_range <= p.max_vel_1 && p.start_range <= p.max_vel_2,
                "acrobot: start_range (" + format_double(p.start_range) + ") must not exceed max_vel_1 or max_vel_2");
  EnvSpec s;
  s.id = "acrobot";
  s.backend = std::move(backend);
  s.state = {{"theta1", "theta2", "dtheta1", "dtheta2"},
             {"rad", "rad", "rad/s", "rad/s"},
             {-kPi, -kPi, -p.max_vel_1, -p.max_vel_2},
             {kPi, kPi, p.max_vel_1, p.max_vel_2}};
  s.observation = {{"cos_theta1", "sin_theta1", "cos_theta2", "sin_theta2", "dtheta1", "dtheta2"},
                   {"", "", "", "", "rad/s", "rad/s"},
                   {-1, -1, -1, -1, -p.max_vel_1, -p.max_vel_2},
                   {1, 1, 1, 1, p.max_vel_1, p.max_vel_2}};
  s.action_names = {"torque_negative", "torque_zero", "torque_positive"};
  s.input_name = "torque";
  s.input_unit = "N m";
  s.max_episode_steps = p.max_episode_steps;
  s.goal = EnvSpec::Goal::kReach;
  return s;
}

void AcrobotRules::sample_state(const Params& p, Rng& rng, std::span<double> state) {
  state[0] = rng.uniform(-p.sample_angle_1_range, p.sample_angle_1_range);
  state[1] = rng.uniform(-p.sample_angle_2_range, p.sample_angle_2_range);
  state[2] = rng.uniform(-p.sample_rate_1_range, p.sample_rate_1_range);
  state[3] = rng.uniform(-p.sample_rate_2_range, p.sample_rate_2_range);
}

void AcrobotRules::start_state(const Params& p, Rng& rng, std::span<double> state) {
  for (int i = 0; i < 4; ++i) state[static_cast<size_t>(i)] = rng.uniform(-p.start_range, p.start_range);
}

void describe_acrobot(const AcrobotParams& p, const AcrobotState& s, double torque, Scene& scene) {
  // theta1 = 0 hangs straight down and positive angles swing toward +x, as Gymnasium draws it
  const double reach = p.link_length_1 + p.link_length_2 + 0.2;
  scene.view_min = {-reach, -reach};
  scene.view_max = {reach, reach};
  const Color ink{0.35f, 0.35f, 0.38f, 1};
  // the goal height, a line across the view
  scene.rect({0, p.goal_height}, {reach, 0.006 * reach}, 0, ink);
  scene.label({-reach + 0.05 * reach, p.goal_height + 0.03 * reach}, "goal", 0.05 * reach, ink, 0);
  const Vec2 pivot{0, 0};
  const double a2 = s.theta1 + s.theta2;
  const Vec2 joint{p.link_length_1 * std::sin(s.theta1), -p.link_length_1 * std::cos(s.theta1)};
  const Vec2 tip{joint.x + p.link_length_2 * std::sin(a2), joint.y - p.link_length_2 * std::cos(a2)};
  const Color link{0.0f, 0.8f, 0.8f, 1}, hinge{0.8f, 0.8f, 0.0f, 1};
  const double half_width = 0.1;  // Gymnasium's links are 0.2 wide, its joints 0.1 in radius
  scene.rect({(pivot.x + joint.x) / 2, (pivot.y + joint.y) / 2}, {half_width, p.link_length_1 / 2}, s.theta1, link);
  scene.rect({(joint.x + tip.x) / 2, (joint.y + tip.y) / 2}, {half_width, p.link_length_2 / 2}, a2, link);
  scene.circle(pivot, 0.1, hinge);
  scene.circle(joint, 0.1, hinge);
  // the joint torque: an arrow across the second link at the joint, its length the fraction of the full torque
  if (torque != 0 && p.torque_magnitude > 0) {
    const double len = 0.35 * std::fabs(torque) / p.torque_magnitude;
    const double dir = torque > 0 ? 1.0 : -1.0;
    const Vec2 along{std::sin(a2), -std::cos(a2)};     // down the second link
    const Vec2 across{-along.y * dir, along.x * dir};  // the direction a positive torque turns it
    const Vec2 from{joint.x + 0.25 * along.x, joint.y + 0.25 * along.y};
    scene.arrow(from, {from.x + len * across.x, from.y + len * across.y}, 0.03, {0.8f, 0.15f, 0.15f, 1});
  }
}

void register_acrobot(std::vector<EnvironmentEntry>& entries) {
  entries.push_back(model_entry<AcrobotRules, AcrobotRk4>(
      "acrobot", "Gymnasium Acrobot-v1 (book dynamics, one RK4 step of 0.2 s)", {{"torque_noise", "0"}}));
}

}  // namespace cipg
