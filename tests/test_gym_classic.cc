// Gymnasium's CartPole-v1 and Acrobot-v1 (envs/cartpole/cartpole.h, envs/acrobot/acrobot.h): trajectories against
// an independent Python reference written from the published equations
// (tests/reference/gym_classic_reference.py), against Gymnasium itself when `python3 -c 'import
// gymnasium'` works (a Gymnasium checkout on PYTHONPATH plus numpy suffices), and the invariants of
// the two tasks. Gymnasium's MountainCar-v0 (envs/mountain_car/gym_mountain_car.h): steps written
// out by hand in Gymnasium's operation order, its bounds, goal, reward and limit (the episodes
// against Gymnasium itself are tests/python/test_gymnasium_parity.py).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/params.h"
#include "envs/acrobot/acrobot.h"
#include "envs/cartpole/cartpole.h"
#include "envs/mountain_car/gym_mountain_car.h"

namespace cipg {
namespace {

constexpr double kPi = 3.141592653589793;

using State4 = std::array<double, 4>;

/// One recorded episode: start state, actions and what the C++ model produced.
struct Episode {
  State4 start{};
  std::vector<int> actions;
  std::vector<State4> states;  // after each step
  std::vector<double> rewards;
  std::vector<bool> terminated;
};

/// One line of the Python script's output.
struct Row {
  State4 state{};
  double reward = 0;
  bool terminated = false;
};

bool shell_ok(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()) == 0; }

bool have_python() { return shell_ok("python3 -c pass"); }
bool have_gymnasium() { return shell_ok("python3 -c 'import gymnasium'"); }

std::string format_full(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

/// Runs the reference script with `args`, feeding `input` on stdin; returns its parsed output.
std::vector<Row> run_script(const std::string& args, const std::string& input) {
  static int calls = 0;
  const std::filesystem::path in =
      std::filesystem::path(testing::TempDir()) /
      ("gym_classic_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".txt");
  {
    std::ofstream f(in);
    f << input;
  }
  const std::string script = std::string(CIPG_SOURCE_DIR) + "/tests/reference/gym_classic_reference.py";
  const std::string command = "python3 '" + script + "' " + args + " < '" + in.string() + "'";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run " + command);
  std::string out;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = ::pclose(pipe);
  std::filesystem::remove(in);
  if (status != 0) throw std::runtime_error(command + " failed with status " + std::to_string(status));
  std::vector<Row> rows;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    std::istringstream fields(line);
    std::string text;
    Row r;
    for (double& v : r.state) {
      fields >> text;
      v = std::strtod(text.c_str(), nullptr);  // repr() text reads back to the exact double
    }
    fields >> text;
    r.reward = std::strtod(text.c_str(), nullptr);
    int term = 0;
    fields >> term;
    r.terminated = term != 0;
    rows.push_back(r);
  }
  return rows;
}

/// The episodes as the script's input: start line, action line.
std::string episodes_input(const std::vector<Episode>& episodes) {
  std::string text;
  for (const Episode& e : episodes) {
    for (double v : e.start) text += format_full(v) + " ";
    text += "\n";
    for (int a : e.actions) text += std::to_string(a) + " ";
    text += "\n";
  }
  return text;
}

/// Every recorded transition (state before, action) as the script's --transitions input.
std::string transitions_input(const std::vector<Episode>& episodes) {
  std::string text;
  for (const Episode& e : episodes)
    for (size_t t = 0; t < e.actions.size(); ++t) {
      const State4& s = t == 0 ? e.start : e.states[t - 1];
      for (double v : s) text += format_full(v) + " ";
      text += std::to_string(e.actions[t]) + "\n";
    }
  return text;
}

/// Difference of component `i`, angles (acrobot 0 and 1) compared modulo 2 pi: a wrap that lands
/// within round-off of +-pi may go either way.
double component_error(double a, double b, bool angle) {
  double d = std::fabs(a - b);
  if (angle) d = std::min(d, std::fabs(d - 2 * kPi));
  return d / std::max(1.0, std::fabs(b));
}

struct Agreement {
  double max_error = 0;  // max over components of |c++ - python| / max(1, |python|)
  int compared = 0;
};

/// Compares the C++ states, rewards and terminal flags row by row over the first `max_steps` steps
/// of each episode, or only up to its first terminal step if `stop_at_terminal`.
Agreement compare(const std::vector<Episode>& episodes, const std::vector<Row>& rows, bool angles, double bound,
                  bool stop_at_terminal, int max_steps = 1 << 30) {
  Agreement a;
  size_t k = 0;
  for (size_t e = 0; e < episodes.size(); ++e) {
    const Episode& ep = episodes[e];
    bool was_terminal = false;
    for (size_t t = 0; t < ep.actions.size(); ++t, ++k) {
      if (k >= rows.size()) {
        ADD_FAILURE() << "the script printed only " << rows.size() << " rows";
        return a;
      }
      if (static_cast<int>(t) >= max_steps || (stop_at_terminal && was_terminal)) continue;
      const Row& r = rows[k];
      for (int i = 0; i < 4; ++i) {
        const double err =
            component_error(ep.states[t][static_cast<size_t>(i)], r.state[static_cast<size_t>(i)], angles && i < 2);
        a.max_error = std::max(a.max_error, err);
        EXPECT_LE(err, bound) << "episode " << e << " step " << t << " component " << i << ": C++ "
                              << format_full(ep.states[t][static_cast<size_t>(i)]) << ", Python "
                              << format_full(r.state[static_cast<size_t>(i)]);
      }
      EXPECT_EQ(ep.terminated[t], r.terminated) << "episode " << e << " step " << t;
      EXPECT_EQ(ep.rewards[t], r.reward) << "episode " << e << " step " << t;
      was_terminal = was_terminal || ep.terminated[t];
      ++a.compared;
    }
  }
  EXPECT_EQ(k, rows.size());
  return a;
}

/// Compares the one-step successors the script computed from every recorded transition.
Agreement compare_transitions(const std::vector<Episode>& episodes, const std::vector<Row>& rows, bool angles,
                              double bound) {
  Agreement a;
  size_t k = 0;
  for (const Episode& ep : episodes)
    for (size_t t = 0; t < ep.actions.size(); ++t, ++k) {
      if (k >= rows.size()) {
        ADD_FAILURE() << "the script printed only " << rows.size() << " rows";
        return a;
      }
      for (int i = 0; i < 4; ++i) {
        const double err = component_error(ep.states[t][static_cast<size_t>(i)], rows[k].state[static_cast<size_t>(i)],
                                           angles && i < 2);
        a.max_error = std::max(a.max_error, err);
        EXPECT_LE(err, bound) << "transition " << k << " component " << i;
      }
      EXPECT_EQ(ep.terminated[t], rows[k].terminated) << "transition " << k;
      EXPECT_EQ(ep.rewards[t], rows[k].reward) << "transition " << k;
      ++a.compared;
    }
  return a;
}

/// Runs `env` from `start` for `steps` steps, choosing actions with `policy(state, rng)`.
template <class Policy>
Episode record(Environment& env, const State4& start, int steps, uint64_t seed, Policy policy) {
  Episode e;
  e.start = start;
  env.set_state(start);
  Rng rng(seed);
  std::vector<double> obs(static_cast<size_t>(env.spec().observation.dim()));
  State4 s = start;
  for (int t = 0; t < steps; ++t) {
    const int a = policy(s, rng);
    const StepResult r = env.step(a, obs);
    env.get_state(s);
    e.actions.push_back(a);
    e.states.push_back(s);
    e.rewards.push_back(r.reward);
    e.terminated.push_back(r.terminated);
  }
  return e;
}

// ---- cart-pole episodes --------------------------------------------------------------------

/// A balancing state feedback with 10% random actions: keeps the pole up for 500 steps.
int balance(const State4& s, Rng& rng) {
  if (rng.bernoulli(0.1)) return rng.uniform_int(2);
  return s[2] + 0.5 * s[3] + 0.05 * s[0] + 0.2 * s[1] > 0 ? 1 : 0;
}

int random_push(const State4&, Rng& rng) { return rng.uniform_int(2); }

/// Balanced 500-step episodes and random episodes that fail and go on falling (200 steps).
std::vector<Episode> cartpole_episodes(const CartPoleParams& p) {
  CartPole env(p);
  std::vector<Episode> episodes;
  Rng starts(11);
  std::vector<State4> from = {{0, 0, 0, 0}, {2.0, 1.0, 0.15, -1.0}, {-2.3, -1.5, -0.2, 2.5}};
  for (int i = 0; i < 4; ++i) {
    State4 s;
    CartPoleRules::start_state(p, starts, s);
    from.push_back(s);
  }
  for (size_t i = 0; i < from.size(); ++i) {
    episodes.push_back(record(env, from[i], 200, 100 + i, random_push));
    if (i == 0 || i >= 3) episodes.push_back(record(env, from[i], 500, 200 + i, balance));
  }
  return episodes;
}

// Measured with glibc's libm (the same for python3's math and the C++ build): the Python reference
// and the C++ model agree bit for bit (max error 0) on all 3900 steps of either integrator,
// long after the pole has fallen; the bound leaves room for a libm whose sin/cos differ from the
// ones python3 uses by an ulp.
constexpr double kReferenceBound = 1e-12;

TEST(GymCartPole, MatchesTheIndependentReferenceTrajectories) {
  if (!have_python()) GTEST_SKIP() << "python3 not found";
  for (CartPoleIntegrator integrator : {CartPoleIntegrator::kEuler, CartPoleIntegrator::kSemiImplicitEuler}) {
    CartPoleParams p;
    p.integrator = integrator;
    const std::vector<Episode> episodes = cartpole_episodes(p);
    const std::string variant = integrator == CartPoleIntegrator::kEuler ? "euler" : "semi_implicit_euler";
    const Agreement a = compare(episodes, run_script("cartpole --variant " + variant, episodes_input(episodes)), false,
                                kReferenceBound, false);
    std::printf("cartpole %s vs reference: %d steps, max relative error %.3g\n", variant.c_str(), a.compared,
                a.max_error);
    EXPECT_EQ(a.compared, 3900);
  }
}

// Gymnasium's numpy evaluates sin and cos with its own SIMD kernels (up to 3 ulp from glibc on an
// AVX-512 machine), so it agrees to round-off rather than to the bit. One step from every recorded
// state: measured max error 2.2e-16 (bound 1e-13). Whole episodes replayed open loop: the upright
// pole is unstable, so the ulps grow (measured 8e-16 after 25 steps, 2.9e-13 after 100, 8e-10
// after 200, O(1) after 500); compared over their first 100 steps up to termination (bound 1e-10).
TEST(GymCartPole, MatchesGymnasiumWhenImportable) {
  if (!have_python() || !have_gymnasium()) GTEST_SKIP() << "python3 with gymnasium not found";
  for (CartPoleIntegrator integrator : {CartPoleIntegrator::kEuler, CartPoleIntegrator::kSemiImplicitEuler}) {
    CartPoleParams p;
    p.integrator = integrator;
    const std::vector<Episode> episodes = cartpole_episodes(p);
    const std::string variant = integrator == CartPoleIntegrator::kEuler ? "euler" : "semi_implicit_euler";
    const Agreement one = compare_transitions(
        episodes,
        run_script("cartpole --engine gymnasium --transitions --variant " + variant, transitions_input(episodes)),
        false, 1e-13);
    // up to termination: Gymnasium rewards the steps after it with 0
    const Agreement whole =
        compare(episodes, run_script("cartpole --engine gymnasium --variant " + variant, episodes_input(episodes)),
                false, 1e-10, true, 100);
    std::printf("cartpole %s vs Gymnasium: one step %.3g, episodes %.3g (%d steps)\n", variant.c_str(), one.max_error,
                whole.max_error, whole.compared);
  }
}

TEST(GymCartPole, TerminatesOnTheFirstStepBeyondTheAngleWithRewardOne) {
  CartPole env;
  const CartPoleParams& p = env.params();
  env.set_state(State4{0, 0, 0, 0});
  double obs[4];
  // pushing right from rest tips the pole to the left until it passes -12 degrees
  int steps = 0;
  StepResult r;
  do {
    r = env.step(1, obs);
    ++steps;
    EXPECT_EQ(r.reward, 1.0);
    EXPECT_EQ(r.applied_input, 10.0);
    EXPECT_EQ(r.terminated, obs[2] < -p.theta_threshold) << steps;
  } while (!r.terminated && steps < 100);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_LT(obs[2], -p.theta_threshold);
  EXPECT_GT(obs[2], -p.theta_threshold - 0.1);  // one step beyond, not more
  EXPECT_EQ(r.discount(), 0.0);
  EXPECT_EQ(p.theta_threshold, 12 * 2 * kPi / 360);
}

TEST(GymCartPole, TerminatesBeyondTheTrackLimitOnlyStrictly) {
  CartPole env;
  double obs[4];
  env.set_state(State4{2.4, 0, 0, 0});  // exactly at the limit: not beyond it after a step at rest
  StepResult r = env.step(0, obs);
  EXPECT_EQ(obs[0], 2.4);
  EXPECT_FALSE(r.terminated);
  env.set_state(State4{2.39, 1.0, 0, 0});
  r = env.step(0, obs);
  EXPECT_EQ(obs[0], 2.39 + 0.02 * 1.0);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 1.0);
  env.set_state(State4{-2.39, -1.0, 0, 0});
  EXPECT_TRUE(env.step(1, obs).terminated);
}

TEST(GymCartPole, OneStepIsTheHandComputedEulerStep) {
  // Gymnasium's step from (0.01, -0.02, 0.03, -0.04) pushing right, written out by hand
  CartPoleParams p;
  const double x = 0.01, v = -0.02, th = 0.03, w = -0.04, f = 10.0;
  const double temp = (f + 0.05 * w * w * std::sin(th)) / 1.1;
  const double th_acc =
      (9.8 * std::sin(th) - std::cos(th) * temp) / (0.5 * (4.0 / 3.0 - 0.1 * std::cos(th) * std::cos(th) / 1.1));
  const double x_acc = temp - 0.05 * th_acc * std::cos(th) / 1.1;
  CartPoleState s;
  s.x = x;
  s.x_dot = v;
  s.theta = th;
  s.theta_dot = w;
  const CartPoleState n = cartpole_step(p, s, cartpole_force(p, 1));
  EXPECT_DOUBLE_EQ(n.x, x + 0.02 * v);
  EXPECT_DOUBLE_EQ(n.x_dot, v + 0.02 * x_acc);
  EXPECT_DOUBLE_EQ(n.theta, th + 0.02 * w);
  EXPECT_DOUBLE_EQ(n.theta_dot, w + 0.02 * th_acc);
  EXPECT_LT(th_acc, 0);  // pushing right tips the pole left
  EXPECT_EQ(cartpole_force(p, 0), -10.0);
}

TEST(GymCartPole, TruncatesAt500StepsWhenBalanced) {
  CartPole env;
  double obs[4];
  env.reset(5, obs);
  Rng rng(7);
  State4 s;
  StepResult r;
  int steps = 0;
  do {
    env.get_state(s);
    r = env.step(balance(s, rng), obs);
    ++steps;
    EXPECT_EQ(r.reward, 1.0);
  } while (!r.done());
  EXPECT_EQ(steps, 500);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(env.spec().max_episode_steps, 500);
}

TEST(GymCartPole, ResetIsDeterministicAndInsideTheStartRange) {
  CartPole a, b;
  double oa[4], ob[4];
  a.reset(42, oa);
  b.reset(42, ob);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(oa[i], ob[i]);
    EXPECT_LE(std::fabs(oa[i]), 0.05);
  }
  b.reset(43, ob);
  EXPECT_NE(oa[0], ob[0]);
  a.reset(oa);  // the stream continues: a new start
  b.reset(42, ob);
  EXPECT_NE(oa[0], ob[0]);
}

TEST(GymCartPole, ObservationsStayInTheBoxAndTrainingStatesAreValid) {
  for (CartPoleIntegrator integrator : {CartPoleIntegrator::kEuler, CartPoleIntegrator::kSemiImplicitEuler}) {
    CartPoleParams p;
    p.integrator = integrator;
    CartPole env(p);
    const EnvSpec& spec = env.spec();
    EXPECT_EQ(spec.id, "cartpole");
    EXPECT_EQ(spec.backend, "analytic");
    EXPECT_EQ(spec.num_actions(), 2);
    EXPECT_EQ(spec.goal, EnvSpec::Goal::kSurvive);
    EXPECT_EQ(spec.observation.high[0], 4.8);  // Gymnasium's box, twice the thresholds
    EXPECT_EQ(spec.observation.high[2], 2 * p.theta_threshold);
    Rng rng(3);
    double obs[4], s[4];
    double lo[4] = {1e9, 1e9, 1e9, 1e9}, hi[4] = {-1e9, -1e9, -1e9, -1e9};
    for (int k = 0; k < 3000; ++k) {
      env.sample_state(rng, s);
      for (int i = 0; i < 4; ++i) lo[i] = std::min(lo[i], s[i]), hi[i] = std::max(hi[i], s[i]);
      env.set_state(s);  // throws if outside the state box
      env.step(rng.uniform_int(2), obs);
      EXPECT_EQ(check_in_box(spec.observation, obs, "observation"), "");
    }
    const double range[4] = {2.4, 2.0, p.theta_threshold, 3.0};
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT(lo[i], -0.99 * range[i]);
      EXPECT_GT(hi[i], 0.99 * range[i]);
      EXPECT_GE(lo[i], -range[i]);
      EXPECT_LE(hi[i], range[i]);
    }
    // whole episodes from the start distribution, the terminal observation included; every
    // state before termination passes set_state
    for (int episode = 0; episode < 200; ++episode) {
      env.reset(static_cast<uint64_t>(episode), obs);
      EXPECT_EQ(check_in_box(spec.observation, obs, "observation"), "");
      StepResult r;
      do {
        r = env.step(rng.uniform_int(2), obs);
        EXPECT_EQ(check_in_box(spec.observation, obs, "observation"), "");
        if (!r.terminated) {
          EXPECT_EQ(check_in_box(spec.state, obs, "state"), "");
        }
      } while (!r.done());
    }
  }
}

TEST(GymCartPole, ParametersBindAndValidate) {
  const CartPoleParams p =
      make_params<CartPoleParams>({{"integrator", "semi_implicit_euler"}, {"tau", "0.01"}}, "test");
  EXPECT_EQ(p.integrator, CartPoleIntegrator::kSemiImplicitEuler);
  EXPECT_EQ(p.tau, 0.01);
  const ParamMap values = param_values(CartPoleParams{});
  EXPECT_EQ(values.at("force_magnitude"), "10");
  EXPECT_EQ(values.at("integrator"), "euler");
  EXPECT_EQ(values.at("max_episode_steps"), "500");
  CartPoleParams bad;
  bad.sample_rate_range = 100;  // beyond theta_threshold / (2 tau)
  EXPECT_THROW(CartPole{bad}, InputError);
}

TEST(GymCartPole, DescribeDrawsTheCartInsideTheView) {
  CartPole env;
  env.set_state(State4{-2.4, 0, 0.2, 0});
  double obs[4];
  env.step(1, obs);
  Scene scene;
  env.describe(scene);
  EXPECT_GT(scene.primitives.size(), 8u);
  EXPECT_LT(scene.view_min.x, obs[0] - 0.2);
  EXPECT_GT(scene.view_max.x, 2.4 + 0.2);
  bool arrow = false;
  for (const Primitive& q : scene.primitives) arrow = arrow || q.kind == Primitive::Kind::kArrow;
  EXPECT_TRUE(arrow);
}

// ---- acrobot episodes ----------------------------------------------------------------------

/// Pumps energy (the torque's power tau * dtheta2 positive) with 20% random actions.
int pump(const State4& s, Rng& rng) {
  if (rng.bernoulli(0.2)) return rng.uniform_int(3);
  return s[3] > 0 ? 2 : 0;
}

int random_torque(const State4&, Rng& rng) { return rng.uniform_int(3); }

/// Episodes from rest, from the training distribution and from fast states at the box corners:
/// they cross the angle wrap and hit the rate bounds.
std::vector<Episode> acrobot_episodes(const AcrobotParams& p) {
  Acrobot env(p);
  std::vector<Episode> episodes;
  Rng starts(21);
  std::vector<State4> from = {{0, 0, 0, 0},
                              {3.1, -3.1, 12.0, 28.0},
                              {kPi, -kPi, 4 * kPi, 9 * kPi},
                              {-kPi, 0.5, -4 * kPi, -9 * kPi},
                              {1.0, 2.0, -3.0, 20.0}};
  for (int i = 0; i < 3; ++i) {
    State4 s;
    AcrobotRules::start_state(p, starts, s);
    from.push_back(s);
    AcrobotRules::sample_state(p, starts, s);
    from.push_back(s);
  }
  for (size_t i = 0; i < from.size(); ++i) {
    episodes.push_back(record(env, from[i], 200, 300 + i, random_torque));
    episodes.push_back(record(env, from[i], 200, 400 + i, pump));
  }
  return episodes;
}

/// Counts the steps of `episodes` that wrapped an angle and that ended at a rate bound.
void count_events(const std::vector<Episode>& episodes, const AcrobotParams& p, int& wraps, int& clips,
                  int& terminals) {
  wraps = clips = terminals = 0;
  for (const Episode& e : episodes)
    for (size_t t = 0; t < e.states.size(); ++t) {
      const State4& before = t == 0 ? e.start : e.states[t - 1];
      const State4& s = e.states[t];
      if (std::fabs(s[0] - before[0]) > kPi || std::fabs(s[1] - before[1]) > kPi) ++wraps;
      if (std::fabs(s[2]) == p.max_vel_1 || std::fabs(s[3]) == p.max_vel_2) ++clips;
      if (e.terminated[t]) ++terminals;
    }
}

TEST(GymAcrobot, MatchesTheIndependentReferenceTrajectories) {
  if (!have_python()) GTEST_SKIP() << "python3 not found";
  for (AcrobotDynamics dynamics : {AcrobotDynamics::kBook, AcrobotDynamics::kNips}) {
    AcrobotParams p;
    p.dynamics = dynamics;
    const std::vector<Episode> episodes = acrobot_episodes(p);
    int wraps, clips, terminals;
    count_events(episodes, p, wraps, clips, terminals);
    EXPECT_GT(wraps, 100);
    EXPECT_GT(clips, 10);
    EXPECT_GT(terminals, 20);
    const std::string variant = dynamics == AcrobotDynamics::kBook ? "book" : "nips";
    // measured: bit for bit (max error 0) over all 4400 steps; the acrobot is chaotic, so any
    // ulp of difference would grow to O(1) within a few dozen steps and fail the bound
    const Agreement a = compare(episodes, run_script("acrobot --variant " + variant, episodes_input(episodes)), true,
                                kReferenceBound, false);
    std::printf("acrobot %s vs reference: %d steps (%d wraps, %d clips, %d terminal), max relative error %.3g\n",
                variant.c_str(), a.compared, wraps, clips, terminals, a.max_error);
  }
}

// Gymnasium's sin and cos differ from glibc's by a few ulp (see the cart-pole), and the acrobot is
// chaotic, so whole Gymnasium episodes drift apart (measured 2.5e-13 after 5 steps, 3.9e-12 after
// 10, 2.5e-8 after 20, 1e-2..1 after 200); the comparison is one step from every recorded state
// (measured max error 8.5e-15, bound 1e-13) and whole episodes over their first 10 steps (bound 1e-9).
TEST(GymAcrobot, MatchesGymnasiumWhenImportable) {
  if (!have_python() || !have_gymnasium()) GTEST_SKIP() << "python3 with gymnasium not found";
  for (AcrobotDynamics dynamics : {AcrobotDynamics::kBook, AcrobotDynamics::kNips}) {
    AcrobotParams p;
    p.dynamics = dynamics;
    const std::vector<Episode> episodes = acrobot_episodes(p);
    const std::string variant = dynamics == AcrobotDynamics::kBook ? "book" : "nips";
    const Agreement one = compare_transitions(
        episodes,
        run_script("acrobot --engine gymnasium --transitions --variant " + variant, transitions_input(episodes)), true,
        1e-13);
    const Agreement whole =
        compare(episodes, run_script("acrobot --engine gymnasium --variant " + variant, episodes_input(episodes)), true,
                1e-9, false, 10);
    std::printf("acrobot %s vs Gymnasium: one step %.3g (%d), first 10 steps of episodes %.3g\n", variant.c_str(),
                one.max_error, one.compared, whole.max_error);
  }
}

TEST(GymAcrobot, RewardIsZeroExactlyOnTheTerminalStep) {
  Acrobot env;
  double obs[6], s[4];
  // from straight up the tip stays above the goal height for a step: terminal, reward 0
  env.set_state(State4{kPi, 0, 0, 0});
  StepResult r = env.step(1, obs);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_FALSE(r.truncated);
  // pumping energy from rest reaches the goal; reward -1 on every step before it
  env.reset(1, obs);
  Rng rng(9);
  int steps = 0;
  do {
    env.get_state(s);
    r = env.step(pump(State4{s[0], s[1], s[2], s[3]}, rng), obs);
    ++steps;
    env.get_state(s);
    const AcrobotState st = read_acrobot_state(s);
    EXPECT_EQ(r.terminated, -std::cos(st.theta1) - std::cos(st.theta2 + st.theta1) > 1.0);
    EXPECT_EQ(r.reward, r.terminated ? 0.0 : -1.0);
  } while (!r.done());
  EXPECT_TRUE(r.terminated) << "no goal in 500 steps";
  EXPECT_LT(steps, 500);
}

TEST(GymAcrobot, TruncatesAt500StepsWithoutTorque) {
  Acrobot env;
  double obs[6];
  env.reset(3, obs);
  StepResult r;
  int steps = 0;
  do {
    r = env.step(1, obs);
    ++steps;
    EXPECT_EQ(r.reward, -1.0);
    EXPECT_EQ(r.applied_input, 0.0);
  } while (!r.done());
  EXPECT_EQ(steps, 500);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
}

TEST(GymAcrobot, ResetIsDeterministicAndObservationsStayInTheBox) {
  Acrobot a, b;
  double oa[6], ob[6], s[4];
  a.reset(42, oa);
  b.reset(42, ob);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(oa[i], ob[i]);
  a.get_state(s);
  for (double v : s) EXPECT_LE(std::fabs(v), 0.1);
  b.reset(43, ob);
  EXPECT_NE(oa[4], ob[4]);
  const EnvSpec& spec = a.spec();
  EXPECT_EQ(spec.id, "acrobot");
  EXPECT_EQ(spec.num_actions(), 3);
  EXPECT_EQ(spec.goal, EnvSpec::Goal::kReach);
  EXPECT_EQ(spec.observation.dim(), 6);
  EXPECT_EQ(spec.observation.high[5], 9 * kPi);
  Rng rng(5);
  for (int k = 0; k < 3000; ++k) {
    a.sample_state(rng, s);
    a.set_state(s);
    for (int t = 0; t < 3; ++t) {
      a.step(rng.uniform_int(3), oa);
      EXPECT_EQ(check_in_box(spec.observation, oa, "observation"), "");
      a.get_state(s);
      EXPECT_EQ(check_in_box(spec.state, s, "state"), "");
      const AcrobotState st = read_acrobot_state(s);
      EXPECT_EQ(oa[0], std::cos(st.theta1));
      EXPECT_EQ(oa[1], std::sin(st.theta1));
      EXPECT_EQ(oa[2], std::cos(st.theta2));
      EXPECT_EQ(oa[3], std::sin(st.theta2));
      EXPECT_EQ(oa[4], st.dtheta1);
      EXPECT_EQ(oa[5], st.dtheta2);
    }
  }
}

TEST(GymAcrobot, WrapAndBoundAreGymnasiums) {
  EXPECT_EQ(wrap_angle(kPi, -kPi, kPi), kPi);  // both ends belong to the range
  EXPECT_EQ(wrap_angle(-kPi, -kPi, kPi), -kPi);
  EXPECT_EQ(wrap_angle(kPi + 0.5, -kPi, kPi), kPi + 0.5 - 2 * kPi);
  EXPECT_EQ(wrap_angle(-7.0, -kPi, kPi), -7.0 + 2 * kPi);
  EXPECT_EQ(wrap_angle(20.0, -kPi, kPi), 20.0 - 2 * kPi - 2 * kPi - 2 * kPi);
  EXPECT_EQ(wrap_angle(370.0, -180.0, 180.0), 10.0);
  EXPECT_EQ(bound(5.0, -1.0, 2.0), 2.0);
  EXPECT_EQ(bound(-5.0, -1.0, 2.0), -1.0);
  EXPECT_EQ(bound(0.5, -1.0, 2.0), 0.5);
}

TEST(GymAcrobot, StepWrapsAnglesAndClipsRatesOfTheRk4Step) {
  const AcrobotParams p;
  Rng rng(13);
  int wrapped = 0, clipped = 0;
  for (int k = 0; k < 2000; ++k) {
    AcrobotState s{rng.uniform(-kPi, kPi), rng.uniform(-kPi, kPi), rng.uniform(-p.max_vel_1, p.max_vel_1),
                   rng.uniform(-p.max_vel_2, p.max_vel_2)};
    const double torque = rng.uniform_int(3) - 1.0;
    const AcrobotState raw = acrobot_rk4(p, s, torque);
    const AcrobotState n = acrobot_step(p, s, torque);
    EXPECT_EQ(n.theta1, wrap_angle(raw.theta1, -kPi, kPi));
    EXPECT_EQ(n.theta2, wrap_angle(raw.theta2, -kPi, kPi));
    EXPECT_LE(std::fabs(n.theta1), kPi);
    EXPECT_LE(std::fabs(n.theta2), kPi);
    // a wrapped angle differs from the raw one by whole periods
    const double periods = (raw.theta1 - n.theta1) / (2 * kPi);
    EXPECT_NEAR(periods, std::round(periods), 1e-12);
    if (raw.theta1 != n.theta1) ++wrapped;
    if (std::fabs(raw.dtheta2) > p.max_vel_2) {
      EXPECT_EQ(n.dtheta2, std::copysign(p.max_vel_2, raw.dtheta2));
      ++clipped;
    } else {
      EXPECT_EQ(n.dtheta2, raw.dtheta2);
    }
    if (std::fabs(raw.dtheta1) > p.max_vel_1) {
      EXPECT_EQ(n.dtheta1, std::copysign(p.max_vel_1, raw.dtheta1));
    }
  }
  EXPECT_GT(wrapped, 100);
  EXPECT_GT(clipped, 10);
}

// The book equations are Lagrange's: the rate of change of the energy along the vector field is
// the joint torque's power, tau * dtheta2. Central differences of step 1e-5 leave 1e-8.
TEST(GymAcrobot, BookDynamicsConserveEnergyUpToTheTorquesPower) {
  Rng rng(17);
  for (AcrobotDynamics dynamics : {AcrobotDynamics::kBook, AcrobotDynamics::kNips}) {
    AcrobotParams p;
    p.dynamics = dynamics;
    double worst = 0;
    for (int k = 0; k < 200; ++k) {
      const AcrobotState s{rng.uniform(-kPi, kPi), rng.uniform(-kPi, kPi), rng.uniform(-4.0, 4.0),
                           rng.uniform(-8.0, 8.0)};
      const double torque = rng.uniform(-1, 1);
      const AcrobotState f = acrobot_derivative(p, s, torque);
      const double h = 1e-5;
      auto along = [&](double e) {
        return acrobot_energy(p, {s.theta1 + e * f.theta1, s.theta2 + e * f.theta2, s.dtheta1 + e * f.dtheta1,
                                  s.dtheta2 + e * f.dtheta2});
      };
      const double rate = (along(h) - along(-h)) / (2 * h);
      worst = std::max(worst, std::fabs(rate - torque * s.dtheta2));
    }
    if (dynamics == AcrobotDynamics::kBook)
      EXPECT_LT(worst, 1e-6);
    else
      EXPECT_GT(worst, 1.0);  // the paper's equations miss a term: not a mechanical system
  }
}

// RK4 with dt = 0.2 conserves energy only to its truncation error: O(dt^5) per step, so at a fixed
// horizon halving dt divides the drift by about 16. Zero torque, 2 s from 100 states with rates
// well below the bounds (the potential spans -19.6..+19.6 J): measured max |E - E0| = 1.42 J at
// dt 0.2 and 0.067 J at dt 0.1 (21x); bounds 3 J and a ratio of at least 10.
TEST(GymAcrobot, ZeroTorqueConservesEnergyToTheRk4Error) {
  auto drift = [](double dt) {
    AcrobotParams p;
    p.dt = dt;
    Rng rng(19);
    double worst = 0;
    for (int k = 0; k < 100; ++k) {
      AcrobotState s{rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-2, 2), rng.uniform(-3, 3)};
      const double e0 = acrobot_energy(p, s);
      const int steps = static_cast<int>(std::lround(2.0 / dt));
      for (int t = 0; t < steps; ++t) {
        s = acrobot_step(p, s, 0.0);
        EXPECT_LT(std::fabs(s.dtheta1), p.max_vel_1);
        EXPECT_LT(std::fabs(s.dtheta2), p.max_vel_2);
        worst = std::max(worst, std::fabs(acrobot_energy(p, s) - e0));
      }
    }
    return worst;
  };
  const double coarse = drift(0.2), fine = drift(0.1);
  std::printf("acrobot energy drift over 2 s: %.3g J (dt 0.2), %.3g J (dt 0.1)\n", coarse, fine);
  EXPECT_LT(coarse, 3.0);
  EXPECT_LT(fine * 10, coarse);
}

TEST(GymAcrobot, TorqueNoiseIsOffByDefaultAndBoundedWhenOn) {
  AcrobotParams p;
  Rng rng(1);
  EXPECT_EQ(acrobot_torque(p, 0, rng), -1.0);
  EXPECT_EQ(acrobot_torque(p, 1, rng), 0.0);
  EXPECT_EQ(acrobot_torque(p, 2, rng), 1.0);
  p.torque_noise = 0.25;
  for (int k = 0; k < 100; ++k) EXPECT_LE(std::fabs(acrobot_torque(p, 2, rng) - 1.0), 0.25);
}

// The training box's angle ranges (sample_angle_1_range, sample_angle_2_range) default to the
// whole circle and bound theta1 and theta2 when narrowed; the rate ranges bound the rates.
TEST(GymAcrobot, TrainingStatesLieInTheirRanges) {
  Rng rng(9);
  double s[4];
  double widest[2] = {0, 0};
  const Acrobot full;
  for (int k = 0; k < 4000; ++k) {
    full.sample_state(rng, s);
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(std::fabs(s[i]), kPi);
      widest[i] = std::max(widest[i], std::fabs(s[i]));
    }
  }
  EXPECT_GT(widest[0], 3.1);  // the whole circle: the largest of 4000 draws is within 0.04 of pi
  EXPECT_GT(widest[1], 3.1);
  const AcrobotParams p = make_params<AcrobotParams>(
      {{"sample_angle_1_range", "0.5"}, {"sample_angle_2_range", "0.25"}, {"sample_rate_1_range", "1"},
       {"sample_rate_2_range", "2"}},
      "test");
  const Acrobot narrow(p);
  double seen[4] = {0, 0, 0, 0};
  for (int k = 0; k < 4000; ++k) {
    narrow.sample_state(rng, s);
    for (int i = 0; i < 4; ++i) seen[i] = std::max(seen[i], std::fabs(s[i]));
  }
  const double range[4] = {0.5, 0.25, 1, 2};
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(seen[i], range[i]) << i;
    EXPECT_GT(seen[i], 0.99 * range[i]) << i;
  }
  EXPECT_THROW(make_params<AcrobotParams>({{"sample_angle_1_range", "4"}}, "test"), InputError);  // beyond pi
}

TEST(GymAcrobot, ParametersBindAndDescribe) {
  const AcrobotParams p = make_params<AcrobotParams>({{"dynamics", "nips"}, {"link_mass_2", "2"}}, "test");
  EXPECT_EQ(p.dynamics, AcrobotDynamics::kNips);
  EXPECT_EQ(p.link_mass_2, 2.0);
  const ParamMap values = param_values(AcrobotParams{});
  EXPECT_EQ(values.at("dynamics"), "book");
  EXPECT_EQ(values.at("dt"), "0.2");
  AcrobotParams bad;
  bad.sample_rate_2_range = 100;
  EXPECT_THROW(Acrobot{bad}, InputError);
  Acrobot env;
  env.set_state(State4{1.0, 0.5, 0, 0});
  double obs[6];
  env.step(2, obs);
  Scene scene;
  env.describe(scene);
  EXPECT_GE(scene.primitives.size(), 6u);
  EXPECT_DOUBLE_EQ(scene.view_max.x, 2.2);
}

using State2 = std::array<double, 2>;

TEST(GymMountainCar, OneStepIsGymnasiumsStepWrittenOut) {
  // Gymnasium: velocity += (action - 1) * force + cos(3 * position) * (-gravity), clip, then position
  GymMountainCar env;
  double obs[2];
  for (int action = 0; action < 3; ++action) {
    const double x = -0.5, v = 0.01;
    env.set_state(State2{x, v});
    const StepResult r = env.step(action, obs);
    const double v1 = v + ((action - 1) * 0.001 + std::cos(3 * x) * (-0.0025));
    EXPECT_EQ(obs[1], v1) << action;
    EXPECT_EQ(obs[0], x + v1) << action;
    EXPECT_EQ(r.reward, -1.0);
    EXPECT_EQ(r.applied_input, action - 1.0);
    EXPECT_FALSE(r.terminated);
  }
  EXPECT_EQ(env.spec().max_episode_steps, 200);
  EXPECT_EQ(env.spec().observation.high[0], 0.6);  // the right bound is 0.6, past the goal at 0.5
}

TEST(GymMountainCar, GoalNeedsPositionAndNonNegativeVelocity) {
  GymMountainCar env;
  double obs[2];
  env.set_state(State2{0.58, 0.07});  // overshoots the right bound: clipped to 0.6, at the goal
  StepResult r = env.step(2, obs);
  EXPECT_EQ(obs[0], 0.6);
  EXPECT_EQ(obs[1], 0.07);  // the velocity is clipped, the position bound does not stop the car
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, -1.0);  // -1 on the terminal step too
  env.set_state(State2{0.56, -0.01});  // past the goal but moving back: not terminal
  r = env.step(0, obs);
  EXPECT_GE(obs[0], 0.5);
  EXPECT_LT(obs[1], 0);
  EXPECT_FALSE(r.terminated);
}

TEST(GymMountainCar, LeftWallStopsOnlyACarMovingLeft) {
  GymMountainCar env;
  double obs[2];
  env.set_state(State2{-1.19, -0.05});
  env.step(0, obs);
  EXPECT_EQ(obs[0], -1.2);
  EXPECT_EQ(obs[1], 0.0);
  env.set_state(State2{-1.2, 0.0});  // at the wall, pushed right by the slope and the thrust
  env.step(2, obs);
  EXPECT_GT(obs[1], 0);
  EXPECT_GT(obs[0], -1.2);
}

TEST(GymMountainCar, CoastingTruncatesAt200StepsWithRewardMinusOne) {
  GymMountainCar env;
  double obs[2];
  env.reset(3, obs);
  EXPECT_GE(obs[0], -0.6);
  EXPECT_LT(obs[0], -0.4);
  EXPECT_EQ(obs[1], 0.0);
  StepResult r;
  int steps = 0;
  double total = 0;
  do {
    r = env.step(1, obs);
    total += r.reward;
    ++steps;
  } while (!r.done());
  EXPECT_EQ(steps, 200);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(total, -200.0);
}

TEST(GymMountainCar, ParametersValidateAndTheSceneIsDrawn) {
  const GymMountainCarParams p = make_params<GymMountainCarParams>({{"goal_velocity", "0.01"}}, "test");
  EXPECT_EQ(p.goal_velocity, 0.01);
  GymMountainCarParams bad;
  bad.goal_position = 0.7;  // beyond the right bound
  EXPECT_THROW(GymMountainCar{bad}, InputError);
  GymMountainCar env;
  env.set_state(State2{0.55, 0.01});
  Scene scene;
  env.describe(scene);
  EXPECT_GE(scene.primitives.size(), 6u);
  EXPECT_GT(scene.view_max.x, 0.6);  // the whole track, up to the right bound, is in view
}

}  // namespace
}  // namespace cipg
