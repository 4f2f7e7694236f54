#include "envs/cartpole/cartpole.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "envs/simd_batch.h"

namespace cipg {

void CartPoleParams::bind(ParamList& p) {
  p.real("gravity", gravity, "m/s^2", "gravitational acceleration g", {0, 100});
  p.real("cart_mass", cart_mass, "kg", "cart mass M", {1e-6, 1e6});
  p.real("pole_mass", pole_mass, "kg", "pole mass m", {1e-6, 1e6});
  p.real("half_length", half_length, "m", "half the pole length l", {1e-6, 1e3});
  p.real("force_magnitude", force_magnitude, "N", "actions push with -F, +F", {0, 1e6});
  p.real("tau", tau, "s", "duration of one control step", {1e-6, 10});
  p.enumeration("integrator", integrator, {"euler", "semi_implicit_euler"},
                "euler: positions and rates from the old state; semi_implicit_euler: rates first");
  p.real("theta_threshold", theta_threshold, "rad", "terminal when |theta| exceeds it", {1e-6, 1.5});
  p.real("x_threshold", x_threshold, "m", "terminal when |x| exceeds it", {1e-6, 1e6});
  p.real("start_range", start_range, "m, m/s, rad, rad/s", "every start component ~ U[-r, r]", {0, 1e6});
  p.real("sample_velocity_range", sample_velocity_range, "m/s", "training x_dot ~ U[-r, r]", {0, 1e6});
  p.real("sample_rate_range", sample_rate_range, "rad/s", "training theta_dot ~ U[-r, r]", {0, 1e6});
  p.integer("max_episode_steps", max_episode_steps, "steps", "truncation limit of an episode", {1, 100000000});
}

void write_gym_cartpole_state(const CartPoleState& s, std::span<double> state) {
  state[0] = s.x;
  state[1] = s.x_dot;
  state[2] = s.theta;
  state[3] = s.theta_dot;
}

CartPoleState read_gym_cartpole_state(std::span<const double> state) {
  CartPoleState s;
  s.x = state[0];
  s.x_dot = state[1];
  s.theta = state[2];
  s.theta_dot = state[3];
  return s;
}

double cartpole_force(const CartPoleParams& p, int action) {
  return action == 1 ? p.force_magnitude : -p.force_magnitude;
}

CartPoleState cartpole_step(const CartPoleParams& p, const CartPoleState& s, double force) {
  // Gymnasium forms these two sums once, in this order, and every expression below keeps its
  // left-to-right evaluation so that the result matches it bit for bit
  const double total_mass = p.pole_mass + p.cart_mass;
  const double polemass_length = p.pole_mass * p.half_length;
  const double cos_t = std::cos(s.theta);
  const double sin_t = std::sin(s.theta);
  const double temp = (force + polemass_length * (s.theta_dot * s.theta_dot) * sin_t) / total_mass;
  const double theta_acc =
      (p.gravity * sin_t - cos_t * temp) / (p.half_length * (4.0 / 3.0 - p.pole_mass * (cos_t * cos_t) / total_mass));
  const double x_acc = temp - polemass_length * theta_acc * cos_t / total_mass;
  CartPoleState n;
  if (p.integrator == CartPoleIntegrator::kEuler) {
    n.x = s.x + p.tau * s.x_dot;
    n.x_dot = s.x_dot + p.tau * x_acc;
    n.theta = s.theta + p.tau * s.theta_dot;
    n.theta_dot = s.theta_dot + p.tau * theta_acc;
  } else {
    n.x_dot = s.x_dot + p.tau * x_acc;
    n.x = s.x + p.tau * n.x_dot;
    n.theta_dot = s.theta_dot + p.tau * theta_acc;
    n.theta = s.theta + p.tau * n.theta_dot;
  }
  return n;
}

bool cartpole_failed(const CartPoleParams& p, const CartPoleState& s) {
  return s.x < -p.x_threshold || s.x > p.x_threshold || s.theta < -p.theta_threshold || s.theta > p.theta_threshold;
}

EnvSpec CartPoleRules::spec(const Params& p, std::string backend) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  // set_state accepts the non-failed positions and angles with rates that cover half the distance
  // to the threshold in one step (60 m/s and 5.2 rad/s by default; an episode from the start
  // distribution stays far below them before it fails)
  const double v_max = p.x_threshold / (2 * p.tau);
  const double w_max = p.theta_threshold / (2 * p.tau);
  require_input(p.start_range <= p.x_threshold && p.start_range <= p.theta_threshold && p.start_range <= v_max &&
                    p.start_range <= w_max,
                "cartpole: start_range (" + format_double(p.start_range) +
                    ") must not exceed x_threshold, theta_threshold or their distances per half step");
  require_input(p.sample_velocity_range <= v_max, "cartpole: sample_velocity_range (" +
                                                      format_double(p.sample_velocity_range) + ") must not exceed " +
                                                      format_double(v_max) + " m/s (x_threshold / (2 tau))");
  require_input(p.sample_rate_range <= w_max, "cartpole: sample_rate_range (" + format_double(p.sample_rate_range) +
                                                  ") must not exceed " + format_double(w_max) +
                                                  " rad/s (theta_threshold / (2 tau))");
  // The observation box is Gymnasium's, twice the thresholds, whenever one step from the state
  // box provably stays inside it: Euler moves a position by at most half a threshold; the
  // semi-implicit step adds tau^2 times a bound of the acceleration over the state box.
  double x_reach = 0.5 * p.x_threshold, theta_reach = 0.5 * p.theta_threshold;
  if (p.integrator == CartPoleIntegrator::kSemiImplicitEuler) {
    const double total_mass = p.pole_mass + p.cart_mass;
    const double pml = p.pole_mass * p.half_length;
    const double temp_max = (p.force_magnitude + pml * w_max * w_max) / total_mass;
    const double theta_acc_max = (p.gravity + temp_max) / (p.half_length * (4.0 / 3.0 - p.pole_mass / total_mass));
    const double x_acc_max = temp_max + pml * theta_acc_max / total_mass;
    x_reach += p.tau * p.tau * x_acc_max;
    theta_reach += p.tau * p.tau * theta_acc_max;
  }
  const double x_bound = x_reach < 0.999 * p.x_threshold ? 2 * p.x_threshold : inf;
  const double theta_bound = theta_reach < 0.999 * p.theta_threshold ? 2 * p.theta_threshold : inf;
  EnvSpec s;
  s.id = "cartpole";
  s.backend = std::move(backend);
  s.state = {{"x", "x_dot", "theta", "theta_dot"},
             {"m", "m/s", "rad", "rad/s"},
             {-p.x_threshold, -v_max, -p.theta_threshold, -w_max},
             {p.x_threshold, v_max, p.theta_threshold, w_max}};
  s.observation = {{"x", "x_dot", "theta", "theta_dot"},
                   {"m", "m/s", "rad", "rad/s"},
                   {-x_bound, -inf, -theta_bound, -inf},
                   {x_bound, inf, theta_bound, inf}};
  s.action_names = {"push_left", "push_right"};
  s.input_name = "force";
  s.input_unit = "N";
  s.max_episode_steps = p.max_episode_steps;
  s.goal = EnvSpec::Goal::kSurvive;
  return s;
}

void CartPoleRules::sample_state(const Params& p, Rng& rng, std::span<double> state) {
  state[0] = rng.uniform(-p.x_threshold, p.x_threshold);
  state[1] = rng.uniform(-p.sample_velocity_range, p.sample_velocity_range);
  state[2] = rng.uniform(-p.theta_threshold, p.theta_threshold);
  state[3] = rng.uniform(-p.sample_rate_range, p.sample_rate_range);
}

void CartPoleRules::start_state(const Params& p, Rng& rng, std::span<double> state) {
  for (int i = 0; i < 4; ++i) state[static_cast<size_t>(i)] = rng.uniform(-p.start_range, p.start_range);
}

void describe_gym_cartpole(const CartPoleParams& p, const CartPoleState& s, double force, Scene& scene) {
  // Gymnasium's proportions for a 1 m pole: a 0.4 m x 0.24 m cart and a 0.08 m wide pole
  const double pole = 2 * p.half_length;
  const double cart_w = 0.4 * pole, cart_h = 0.24 * pole;
  const double reach = p.x_threshold + 0.6 * pole;  // the whole track and a cart at either limit
  scene.view_min = {-reach, -0.6 * pole};
  scene.view_max = {reach, 1.5 * pole};
  const Color ink{0.35f, 0.35f, 0.38f, 1};
  const Color limit{0.75f, 0.2f, 0.2f, 1};
  const double track_y = -0.5 * cart_h - 0.02 * pole;
  scene.rect({0, track_y}, {reach, 0.006 * pole}, 0, ink);
  for (double side : {-1.0, 1.0}) {
    scene.rect({side * p.x_threshold, track_y + 0.1 * pole}, {0.008 * pole, 0.1 * pole}, 0, limit);
    scene.label({side * p.x_threshold, track_y - 0.15 * pole},
                side < 0 ? "-" + format_double(p.x_threshold) : format_double(p.x_threshold), 0.06 * pole, ink, 0.5);
  }
  scene.rect({0, track_y - 0.03 * pole}, {0.004 * pole, 0.03 * pole}, 0, ink);
  // cart with wheels
  scene.rect({s.x, 0}, {cart_w / 2, cart_h / 2}, 0, {0.2f, 0.35f, 0.65f, 1});
  for (double side : {-1.0, 1.0})
    scene.circle({s.x + side * cart_w * 0.3, -cart_h / 2}, 0.1 * cart_w, {0.15f, 0.15f, 0.15f, 1});
  // the failure angles as faint rays from the pivot, then the pole (rotated by -theta: positive leans to +x)
  const Vec2 pivot{s.x, cart_h / 2};
  for (double side : {-1.0, 1.0}) {
    const double a = side * p.theta_threshold;
    scene.polyline({pivot, {pivot.x + 1.1 * pole * std::sin(a), pivot.y + 1.1 * pole * std::cos(a)}}, 0.006 * pole,
                   {0.75f, 0.2f, 0.2f, 0.45f});
  }
  const Vec2 center{pivot.x + p.half_length * std::sin(s.theta), pivot.y + p.half_length * std::cos(s.theta)};
  scene.rect(center, {0.04 * pole, p.half_length}, -s.theta, {0.8f, 0.6f, 0.4f, 1});
  scene.circle(pivot, 0.05 * pole, {0.5f, 0.5f, 0.8f, 1});
  // the push: an arrow against the cart's side, its length the fraction of the full force
  if (force != 0 && p.force_magnitude > 0) {
    const double len = 0.6 * cart_w * std::fabs(force) / p.force_magnitude;
    const double dir = force > 0 ? 1.0 : -1.0;
    const double tail = s.x - dir * (cart_w / 2 + len + 0.02 * pole);
    scene.arrow({tail, 0}, {tail + dir * len, 0}, 0.03 * pole, {0.8f, 0.15f, 0.15f, 1});
  }
}

void register_cartpole(std::vector<EnvironmentEntry>& entries) {
  EnvironmentEntry e =
      model_entry<CartPoleRules, CartPoleEuler>("cartpole", "Gymnasium CartPole-v1 (Euler, tau 0.02 s, 500 steps)");
  e.make_batch = simd_batch<CartPoleRules, CartPoleEuler>(cartpole_batch_step);
  e.batch_is_simd = true;
  entries.push_back(std::move(e));
}

}  // namespace cipg
