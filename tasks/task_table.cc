#include "tasks/task_table.h"

#include <numbers>

namespace cipg {
namespace {

// critic_xi of the paper's four: 1e-4 for the CIPG critics and TD(0) (which ignores it), 1 for RLSTD.
const std::vector<std::pair<std::string, double>> kPaperXi = {
    {"c-pg", 1e-4}, {"rlstd-pg", 1.0}, {"cipg-rrc", 1e-4}, {"cipg-frrc", 1e-4}};

RbfAxis axis(int component, std::vector<double> centers, double scale, std::string param, std::string unit,
             std::string doc) {
  RbfAxis a;
  a.component = component;
  a.centers = std::move(centers);
  a.scale = scale;
  a.scale_param = std::move(param);
  a.scale_unit = std::move(unit);
  a.scale_doc = std::move(doc);
  return a;
}

FeatureLayout rbf(std::vector<RbfAxis> axes, double sigma, std::string param, std::string doc) {
  FeatureLayout f;
  f.axes = std::move(axes);
  f.sigma = sigma;
  f.sigma_param = std::move(param);
  f.sigma_doc = std::move(doc);
  return f;
}

Task chain() {
  Task t;
  t.id = "chain";
  t.title = "20-state chain walk (paper Sec. V.A, Figs. 2-4)";
  t.protocol = {1000, 20, 0.9, 100, kPaperXi, 100, 0};  // [paper]
  // n = N/2 + 2 = 12: [1, RBFs at s = 1, 3, ..., N + 1]; sigma is OPEN (unreadable in the OCR)
  RbfAxis states;
  states.grid_step = 2;
  states.grid_beyond_high = 1;
  states.grid_bound_param = "num_states";
  t.features = rbf({states}, 4.0, "chain_sigma", "RBF width of the chain features (OPEN in the paper)");
  t.features.sigma_unit = "states";
  t.metrics = {"mse_vstar", "mse_vpi"};
  t.cost = {12, 0};
  t.paper = true;
  t.value_errors = chain_value_errors;
  t.gymnasium.name = "PaperChain-v0";
  t.gymnasium.render_fps = 4;  // [choice] one state per step, slow enough to follow
  t.check_params = [](const ProtocolParams& p) -> std::string {
    if (p.gamma < 1) return "";
    return "gamma = 1 is invalid on the chain (it never terminates, so V* and V^pi are undefined); expected gamma in "
           "[0, 1)";
  };
  return t;
}

Task pendulum() {
  Task t;
  t.id = "pendulum";
  t.title = "inverted pendulum on a cart (paper Sec. V.B, Figs. 6-7)";
  t.protocol = {3000, 30, 0.96, 1000, kPaperXi, 100, 0};  // [paper]; xi OPEN (given for Figs. 2-4 only)
  // n = 10: [1, 9 RBFs on {-0.5, 0, 0.5}^2 of (theta / (pi/2), theta_dot / 2)]
  t.features = rbf({axis(0, {-0.5, 0.0, 0.5}, std::numbers::pi / 2, "pendulum_theta_scale", "rad", "theta normalisation"),
                    axis(1, {-0.5, 0.0, 0.5}, 2.0, "pendulum_rate_scale", "rad/s", "theta_dot normalisation")},
                   0.5, "pendulum_sigma", "RBF width of the pendulum features");
  t.metrics = {"mean_steps", "success_rate", "mean_return"};
  t.cost = {10, 300};
  t.paper = true;
  t.physics_backend = "bullet";
  t.gymnasium.name = "PaperPendulum-v0";
  t.gymnasium.reward_threshold = 0;  // a return of 0: no failure within the 3000 steps, a success [paper]
  t.gymnasium.render_fps = 10;       // dt = 0.1 s: real time
  return t;
}

Task mountain_car() {
  Task t;
  t.id = "mountain_car";
  t.title = "mountain car (paper Sec. V.C, Figs. 9-10)";
  t.protocol = {1000, 20, 0.99, 1000, kPaperXi, 100, 0};  // [paper]; gamma and xi OPEN
  // n = 13: [1, 12 RBFs on {-1.1, -0.6, -0.1, 0.4} x {-0.7, 0, 0.7} of (x, v / 0.07)]
  t.features = rbf({axis(0, {-1.1, -0.6, -0.1, 0.4}, 1.0, "car_position_scale", "unit", "x normalisation"),
                    axis(1, {-0.7, 0.0, 0.7}, 0.07, "car_velocity_scale", "unit/step", "v normalisation")},
                   0.5, "car_sigma", "RBF width of the mountain-car features");
  // the paper says it normalises x to [-1, 1] (offset -0.35, scale 0.85); the default keeps raw x,
  // on which the paper's centres span the track (OPEN, docs/reading.md)
  t.features.axes[0].offset_param = "car_position_offset";
  t.features.axes[0].offset_doc = "x normalisation offset: z = (x - offset) / scale (OPEN)";
  t.metrics = {"mean_steps", "success_rate", "mean_return"};
  t.cost = {13, 600};
  t.paper = true;
  t.physics_backend = "box2d";
  t.gymnasium.name = "PaperMountainCar-v0";
  t.gymnasium.reward_threshold = 1;  // a return of 1: the goal reached within the 5000 steps, a success [paper]
  t.gymnasium.render_fps = 30;       // [Gymnasium MountainCar-v0]
  return t;
}

// Gymnasium's CartPole-v1: 82 features, RBFs on a 3^4 grid of the scaled observation
//   (x / 2.4, x_dot / 2, theta / 0.2094, theta_dot / 3), centres {-1, 0, 1}, sigma 0.5 [choice]
Task cartpole() {
  Task t;
  t.id = "cartpole";
  t.title = "Gymnasium CartPole-v1 (not in the paper)";
  t.protocol = {1000, 20, 0.95, 1000, kPaperXi, 100, 0};  // [choice] (docs/tasks.md)
  const std::vector<double> c = {-1.0, 0.0, 1.0};
  t.features = rbf({axis(0, c, 2.4, "cartpole_x_scale", "m", "x normalisation"),
                    axis(1, c, 2.0, "cartpole_velocity_scale", "m/s", "x_dot normalisation"),
                    axis(2, c, 12 * 2 * std::numbers::pi / 360, "cartpole_theta_scale", "rad", "theta normalisation"),
                    axis(3, c, 3.0, "cartpole_rate_scale", "rad/s", "theta_dot normalisation")},
                   0.5, "cartpole_sigma", "RBF width of the cart-pole features");
  t.metrics = {"mean_steps", "success_rate", "mean_return"};
  t.cost = {82, 200};
  t.gymnasium = {"CartPole-v1", true, 475, 50};  // [Gymnasium CartPole-v1; 50 fps = tau 0.02 s]
  return t;
}

// Gymnasium's Acrobot-v1: 37 features, RBFs on (cos th1, sin th1) at {-1, 1} and (dth1 / pi,
//   dth2 / 2pi) at {-1, 0, 1}, sigma 0.75 [choice]: what an energy-pumping policy needs (the sign of
//   dth1 and where link 1 points); the second link's angle is left out to keep n small.
// Protocol [choice] (docs/tasks.md): samples along episodes from the hanging start (sampling =
//   trajectory; the i.i.d. samples of the paper's tasks learn nothing here), gamma 0.99 (the goal
//   is about 100 steps away), RLSTD-PG's ridge xi = 100 (at xi = 1 it does not learn), and for
//   CIPG psi at the behaviour policy with xi = 0.1 (psi at u lets u run away from u_b).
Task acrobot() {
  Task t;
  t.id = "acrobot";
  t.title = "Gymnasium Acrobot-v1 (not in the paper)";
  t.protocol = {1000, 20, 0.99, 1000, {{"c-pg", 1e-4}, {"rlstd-pg", 100.0}, {"cipg-rrc", 0.1}, {"cipg-frrc", 0.1}},
                100, 0};
  t.algorithm_settings = {{"sampling", "trajectory"}, {"psi_policy", "behaviour"}};
  const std::vector<double> unit = {-1.0, 1.0}, c = {-1.0, 0.0, 1.0};
  t.features = rbf({axis(0, unit, 1.0, "", "", ""), axis(1, unit, 1.0, "", "", ""),
                    axis(4, c, std::numbers::pi, "acrobot_rate1_scale", "rad/s", "dtheta1 normalisation"),
                    axis(5, c, 2 * std::numbers::pi, "acrobot_rate2_scale", "rad/s", "dtheta2 normalisation")},
                   0.75, "acrobot_sigma", "RBF width of the acrobot features");
  t.metrics = {"mean_steps", "success_rate", "mean_return"};
  t.cost = {37, 300};
  t.gymnasium = {"Acrobot-v1", true, -100, 15};  // [Gymnasium Acrobot-v1]
  return t;
}

// Gymnasium's MountainCar-v0 (envs/mountain_car/gym_mountain_car.h): the paper's car task on
// Gymnasium's car (reward -1 per step, 200 steps, right bound 0.6); protocol and features as the
// paper's car [choice], with their own parameter names.
Task gym_mountain_car() {
  Task t;
  t.id = "gym_mountain_car";
  t.title = "Gymnasium MountainCar-v0 (not in the paper)";
  t.protocol = {1000, 20, 0.99, 1000, kPaperXi, 100, 0};
  t.features = rbf({axis(0, {-1.1, -0.6, -0.1, 0.4}, 1.0, "gym_car_position_scale", "unit", "x normalisation"),
                    axis(1, {-0.7, 0.0, 0.7}, 0.07, "gym_car_velocity_scale", "unit/step", "v normalisation")},
                   0.5, "gym_car_sigma", "RBF width of the Gymnasium mountain-car features");
  t.metrics = {"mean_steps", "success_rate", "mean_return"};
  t.cost = {13, 200};
  t.gymnasium = {"MountainCar-v0", true, -110, 30};  // [Gymnasium MountainCar-v0]
  return t;
}

}  // namespace

std::vector<Task> builtin_tasks() {
  return {chain(), pendulum(), mountain_car(), cartpole(), acrobot(), gym_mountain_car()};
}

}  // namespace cipg
