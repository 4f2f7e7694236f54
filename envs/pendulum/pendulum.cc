#include "envs/pendulum/pendulum.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "core/interrupt.h"
#include "envs/simd_batch.h"

namespace cipg {

void PendulumParams::bind(ParamList& p, const std::string& substeps_doc) {
  p.real("gravity", gravity, "m/s^2", "gravitational acceleration g", {0, 100});
  p.real("pole_mass", pole_mass, "kg", "pole mass m", {1e-6, 1e6});
  p.real("cart_mass", cart_mass, "kg", "cart mass M", {1e-6, 1e6});
  p.real("half_length", half_length, "m", "half the pole length l", {1e-6, 1e3});
  p.real("force_magnitude", force_magnitude, "N", "actions apply -F, 0, +F", {0, 1e6});
  p.real("noise_amplitude", noise_amplitude, "N", "uniform force noise in [-a, a]; 0 is off", {0, 1e6});
  p.real("dt", dt, "s", "duration of one control step", {1e-6, 10});
  p.integer("substeps", substeps, "", substeps_doc, {1, 1000000});
  p.real("failure_angle", failure_angle, "rad", "terminal when |theta| exceeds it", {1e-6, 3.2});
  p.real("start_range", start_range, "rad, rad/s", "start theta and theta_dot ~ U[-r, r]", {0, 1.5});
  p.real("sample_rate_range", sample_rate_range, "rad/s", "training theta_dot ~ U[-r, r]", {0, 10});
  p.integer("max_episode_steps", max_episode_steps, "steps", "truncation limit of an episode", {1, 100000000});
}

namespace {

// Constants of eq. 31 computed once per control step instead of once per derivative evaluation
// (the divisions were a quarter of the step's cost).
struct CartPoleConstants {
  double a, ml, g, four_l_thirds;
};

CartPoleConstants constants_of(const PendulumParams& p) {
  return {1.0 / (p.pole_mass + p.cart_mass), p.pole_mass * p.half_length, p.gravity, 4.0 * p.half_length / 3.0};
}

CartPoleState derivative(const CartPoleConstants& c, const CartPoleState& s, double force) {
  const double sin_t = std::sin(s.theta);
  const double cos_t = std::cos(s.theta);
  const double w2 = s.theta_dot * s.theta_dot;
  // eq. 31, with sin(2 th)/2 = sin th cos th
  const double theta_dd = (c.g * sin_t - c.a * c.ml * s.theta_dot * s.theta_dot * sin_t * cos_t - c.a * cos_t * force) /
                          (c.four_l_thirds - c.a * c.ml * cos_t * cos_t);
  const double x_dd = c.a * (force + c.ml * (w2 * sin_t - theta_dd * cos_t));
  return {s.theta_dot, theta_dd, s.x_dot, x_dd};
}

CartPoleState axpy(const CartPoleState& s, double h, const CartPoleState& d) {
  return {s.theta + h * d.theta, s.theta_dot + h * d.theta_dot, s.x + h * d.x, s.x_dot + h * d.x_dot};
}

}  // namespace

CartPoleState cartpole_derivative(const PendulumParams& p, const CartPoleState& s, double force) {
  return derivative(constants_of(p), s, force);
}

CartPoleState cartpole_integrate(const PendulumParams& p, CartPoleState s, double force, double duration,
                                 int substeps) {
  const CartPoleConstants c = constants_of(p);
  const double h = duration / substeps;
  for (int i = 0; i < substeps && !substep_interrupted(i); ++i) {
    const CartPoleState k1 = derivative(c, s, force);
    const CartPoleState k2 = derivative(c, axpy(s, h / 2, k1), force);
    const CartPoleState k3 = derivative(c, axpy(s, h / 2, k2), force);
    const CartPoleState k4 = derivative(c, axpy(s, h, k3), force);
    s.theta += h / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta);
    s.theta_dot += h / 6 * (k1.theta_dot + 2 * k2.theta_dot + 2 * k3.theta_dot + k4.theta_dot);
    s.x += h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
    s.x_dot += h / 6 * (k1.x_dot + 2 * k2.x_dot + 2 * k3.x_dot + k4.x_dot);
  }
  return s;
}

double cartpole_energy(const PendulumParams& p, const CartPoleState& s) {
  const double m = p.pole_mass, l = p.half_length;
  const double kinetic = 0.5 * (p.cart_mass + m) * s.x_dot * s.x_dot + m * l * s.x_dot * s.theta_dot * std::cos(s.theta) +
                         (2.0 / 3.0) * m * l * l * s.theta_dot * s.theta_dot;
  return kinetic + m * p.gravity * l * std::cos(s.theta);
}

double cartpole_momentum(const PendulumParams& p, const CartPoleState& s) {
  return (p.cart_mass + p.pole_mass) * s.x_dot + p.pole_mass * p.half_length * s.theta_dot * std::cos(s.theta);
}

EnvSpec PendulumRules::spec(const Params& p, std::string backend) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double pi = 3.141592653589793;
  require_input(p.start_range <= p.failure_angle,
                "pendulum: start_range (" + format_double(p.start_range) + ") must not exceed failure_angle (" +
                    format_double(p.failure_angle) + "): start states would already have failed");
  EnvSpec s;
  s.id = "pendulum";
  s.backend = std::move(backend);
  // set_state accepts any non-failed angle and a rate below one that could flip the rod in one step
  s.state = {{"theta", "theta_dot", "x", "x_dot"}, {"rad", "rad/s", "m", "m/s"},
             {-p.failure_angle, -10, -1e6, -1e3}, {p.failure_angle, 10, 1e6, 1e3}};
  // a step starts with |theta| <= failure angle and |theta_dot| <= 10 + 0.1 s of bounded
  // acceleration, so with a failure angle up to pi/2 it ends inside (-pi, pi); angles are not
  // wrapped, so a larger failure angle (a free swing) leaves theta unbounded
  const double theta_bound = p.failure_angle <= pi / 2 ? pi : inf;
  s.observation = {{"theta", "theta_dot"}, {"rad", "rad/s"}, {-theta_bound, -inf}, {theta_bound, inf}};
  s.action_names = {"push_left", "none", "push_right"};
  s.input_name = "force";
  s.input_unit = "N";
  s.max_episode_steps = p.max_episode_steps;
  s.goal = EnvSpec::Goal::kSurvive;
  return s;
}

void PendulumRules::sample_state(const Params& p, Rng& rng, std::span<double> state) {
  state[0] = rng.uniform(-p.failure_angle, p.failure_angle);
  state[1] = rng.uniform(-p.sample_rate_range, p.sample_rate_range);
  state[2] = 0;
  state[3] = 0;
}

void PendulumRules::start_state(const Params& p, Rng& rng, std::span<double> state) {
  state[0] = rng.uniform(-p.start_range, p.start_range);
  state[1] = rng.uniform(-p.start_range, p.start_range);
  state[2] = 0;
  state[3] = 0;
}

double PendulumRules::input(const Params& p, int action, Rng& rng) {
  const double noise = rng.uniform(-p.noise_amplitude, p.noise_amplitude);
  return (action - 1) * p.force_magnitude + noise;
}

void describe_cartpole(const PendulumParams& p, const CartPoleState& s, double applied_force, Scene& scene) {
  const double pole = 2 * p.half_length;
  const double cart_w = 0.5 * pole, cart_h = 0.25 * pole;
  const double span = 1.6 * pole;  // half the visible track; the view follows the cart
  scene.view_min = {s.x - span, -0.5 * pole};
  scene.view_max = {s.x + span, 1.2 * pole};
  const Color ink{0.35f, 0.35f, 0.38f, 1};
  // track with a tick every 0.5 m and the position in metres under every whole metre
  const double track_y = -0.5 * cart_h - 0.02 * pole;
  scene.rect({s.x, track_y}, {2 * span, 0.012 * pole}, 0, ink);
  for (double k = std::floor((s.x - 2 * span) / 0.5); k * 0.5 <= s.x + 2 * span; k += 1) {
    const double tick = 0.5 * k;
    const bool metre = std::fmod(k, 2.0) == 0;
    scene.rect({tick, track_y - 0.04 * pole}, {0.006 * pole, (metre ? 0.04 : 0.025) * pole}, 0,
               {0.5f, 0.5f, 0.52f, 1});
    if (metre) {
      char text[32];
      std::snprintf(text, sizeof text, "%g", tick == 0 ? 0.0 : tick);
      scene.label({tick, track_y - 0.2 * pole}, text, 0.07 * pole, ink, 0.5);
    }
  }
  // cart with wheels
  scene.rect({s.x, 0}, {cart_w / 2, cart_h / 2}, 0, {0.2f, 0.35f, 0.65f, 1});
  for (double side : {-1.0, 1.0})
    scene.circle({s.x + side * cart_w * 0.3, -cart_h / 2}, 0.08 * cart_w, {0.15f, 0.15f, 0.15f, 1});
  // pole: centre at the pivot plus l along the pole, rotated by -theta (positive theta leans to +x)
  const Vec2 pivot{s.x, cart_h / 2};
  const Vec2 center{pivot.x + p.half_length * std::sin(s.theta), pivot.y + p.half_length * std::cos(s.theta)};
  scene.rect(center, {0.025 * pole, p.half_length}, -s.theta, {0.85f, 0.55f, 0.2f, 1});
  scene.circle(pivot, 0.035 * pole, {0.1f, 0.1f, 0.1f, 1});
  // force arrow pushing on the cart's side, length proportional to the force (50 N -> half a cart width)
  if (std::fabs(applied_force) > 1e-9) {
    const double len = 0.5 * cart_w * applied_force / 50.0;
    const double y = 0;
    const double start = s.x + (applied_force > 0 ? -cart_w / 2 - std::fabs(len) - 0.02 : cart_w / 2 + std::fabs(len) + 0.02);
    scene.arrow({start, y}, {start + len, y}, 0.03 * pole, {0.8f, 0.15f, 0.15f, 1});
  }
}

void write_cartpole_state(const CartPoleState& s, std::span<double> state) {
  state[0] = s.theta;
  state[1] = s.theta_dot;
  state[2] = s.x;
  state[3] = s.x_dot;
}

void write_cartpole_observation(const CartPoleState& s, std::span<double> observation) {
  observation[0] = s.theta;
  observation[1] = s.theta_dot;
}

CartPoleState read_cartpole_state(std::span<const double> state) { return {state[0], state[1], state[2], state[3]}; }

bool PendulumRules::terminal(const Params& p, const State& s) { return std::fabs(s.theta) > p.failure_angle; }

void register_pendulum(std::vector<EnvironmentEntry>& entries) {
  EnvironmentEntry e = model_entry<PendulumRules, PendulumRk4>(
      "pendulum", "inverted pendulum on a cart, eq. 31 integrated with RK4", {{"noise_amplitude", "0"}});
  e.make_batch = simd_batch<PendulumRules, PendulumRk4>(pendulum_batch_step);
  e.batch_is_simd = true;
  entries.push_back(std::move(e));
}

}  // namespace cipg
