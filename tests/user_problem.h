#pragma once
// A problem as a user writes it outside the library (tests/test_user_view.cc and
// tests/test_user_view_python.cc register it): its rules once (DriftRules), its analytic dynamics
// (DriftEuler) and its own SIMD kernel (Highway, statically dispatched: the instruction set this
// file is compiled for), registered with the pair as its batch. Nothing in envs/ names it.
//
// A cart on a rail, position x (m) and velocity v (m/s), pushed by (action - 1) * push plus
// U[-noise, noise] (N per kg) for dt seconds with semi-implicit Euler: v' = v + dt u, x' = x + dt v'.
// Terminal (reward -1) when |x| > limit, reward 0 otherwise. The kernel performs the same
// operations in the same order as DriftEuler, so its lanes equal the scalar model bit for bit.

#include <hwy/highway.h>

#include <span>
#include <string>

#include "core/params.h"
#include "envs/model.h"
#include "envs/registry.h"
#include "envs/simd_batch.h"

namespace user_problem {

/// Parameters of the drifting cart.
struct DriftParams {
  double dt = 0.1;      ///< s per control step
  double push = 1.0;    ///< m/s^2 of the actions -push, 0, +push
  double noise = 0.2;   ///< m/s^2: uniform noise on the push
  double limit = 1.0;   ///< m: terminal beyond +-limit
  int max_episode_steps = 100;

  void bind(cipg::ParamList& p) {
    p.real("dt", dt, "s", "duration of one control step", {1e-6, 10});
    p.real("push", push, "m/s^2", "acceleration of the actions", {0, 100});
    p.real("noise", noise, "m/s^2", "uniform noise on the acceleration", {0, 100});
    p.real("limit", limit, "m", "terminal beyond +-limit", {1e-3, 100});
    p.integer("max_episode_steps", max_episode_steps, "steps", "truncation limit", {1, 100000000});
  }
};

struct DriftState {
  double x = 0, v = 0;
};

/// The drifting cart's rules, for every backend and the kernel.
struct DriftRules {
  using Params = DriftParams;
  using State = DriftState;
  static cipg::EnvSpec spec(const Params& p, std::string backend) {
    cipg::EnvSpec s;
    s.id = "user_drift";
    s.backend = std::move(backend);
    s.state = {{"x", "v"}, {"m", "m/s"}, {-p.limit, -100}, {p.limit, 100}};
    s.observation = {{"x", "v"}, {"m", "m/s"}, {-p.limit - 20, -200}, {p.limit + 20, 200}};
    s.action_names = {"left", "none", "right"};
    s.input_name = "acceleration";
    s.input_unit = "m/s^2";
    s.max_episode_steps = p.max_episode_steps;
    s.goal = cipg::EnvSpec::Goal::kSurvive;
    return s;
  }
  static void start_state(const Params&, cipg::Rng& rng, std::span<double> s) {
    s[0] = rng.uniform(-0.1, 0.1);
    s[1] = 0;
  }
  static void sample_state(const Params& p, cipg::Rng& rng, std::span<double> s) {
    s[0] = rng.uniform(-p.limit, p.limit);
    s[1] = rng.uniform(-1, 1);
  }
  static double input(const Params& p, int action, cipg::Rng& rng) {
    return (action - 1) * p.push + rng.uniform(-p.noise, p.noise);
  }
  static State read(std::span<const double> s) { return {s[0], s[1]}; }
  static void write(const State& s, std::span<double> out) {
    out[0] = s.x;
    out[1] = s.v;
  }
  static void observe(const Params&, const State& s, std::span<double> o) { write(s, o); }
  static bool terminal(const Params& p, const State& s) { return s.x < -p.limit || s.x > p.limit; }
  static double reward(const Params&, bool terminated) { return terminated ? -1.0 : 0.0; }
  static void describe(const Params& p, const State& s, double, cipg::Scene& scene) {
    scene.view_min = {-p.limit - 0.2, -0.5};
    scene.view_max = {p.limit + 0.2, 0.5};
    scene.circle({s.x, 0}, 0.05, {0.8f, 0.2f, 0.2f, 1});
  }
};

/// The analytic dynamics: one semi-implicit Euler step.
struct DriftEuler {
  using Params = DriftParams;
  static constexpr const char* kBackend = "analytic";
  explicit DriftEuler(const Params&) {}
  void write(const Params&, const DriftState&) {}
  DriftState advance(const Params& p, const DriftState& s, double u) const {
    DriftState n;
    n.v = s.v + p.dt * u;
    n.x = s.x + p.dt * n.v;
    return n;
  }
};

/// The kernel: DriftEuler on the rows (x, v), whole vectors (rows are padded to 16 lanes).
inline void drift_kernel(const DriftParams& p, double* const* rows, const double* u, double* done, int count) {
  namespace hn = hwy::HWY_NAMESPACE;
  const hn::ScalableTag<double> d;
  const auto dt = hn::Set(d, p.dt), hi = hn::Set(d, p.limit), lo = hn::Neg(hi);
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0);
  double* x = rows[0];
  double* v = rows[1];
  for (int i = 0; i < count; i += static_cast<int>(hn::Lanes(d))) {
    const auto vi = hn::Add(hn::LoadU(d, v + i), hn::Mul(dt, hn::LoadU(d, u + i)));
    const auto xi = hn::Add(hn::LoadU(d, x + i), hn::Mul(dt, vi));
    hn::StoreU(vi, d, v + i);
    hn::StoreU(xi, d, x + i);
    hn::StoreU(hn::IfThenElse(hn::Or(hn::Lt(xi, lo), hn::Gt(xi, hi)), one, zero), d, done + i);
  }
}

/// Registers (user_drift, analytic) with its kernel as its batch, once.
inline void register_drift() {
  static const bool once = [] {
    cipg::EnvironmentEntry e =
        cipg::model_entry<DriftRules, DriftEuler>("user_drift", "a user's cart on a rail with its own SIMD kernel");
    e.make_batch = cipg::simd_batch<DriftRules, DriftEuler>(drift_kernel);
    e.batch_is_simd = true;
    cipg::register_environment(std::move(e));
    return true;
  }();
  (void)once;
}

}  // namespace user_problem
