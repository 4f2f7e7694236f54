// SIMD batches of the analytic mountain car, pendulum and Gymnasium cart-pole (envs/batch_env.h).
//
// The kernels are compiled once per instruction set by Highway's foreach_target and chosen at run
// time (HWY_DYNAMIC_DISPATCH), so a binary built for plain x86-64 still uses AVX2 where the CPU has
// it. Every kernel repeats its scalar model's floating-point operations in the same order, with
// separate multiplies and adds (no fused multiply-add, as -ffp-contract=off compiles the scalar
// model), and takes every constant from the scalar model's parameter struct; the only difference
// from the scalar model is Highway's vectorised sin and cos in place of libm's (at most 3 ulp each).
// Lanes are independent and the tail of a row is computed in full vectors (rows are padded), so a
// lane's result does not depend on the batch size or on its lane index.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "envs/batch_analytic.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "core/interrupt.h"
#include "envs/cartpole/cartpole.h"
#include "envs/mountain_car/mountain_car.h"
#include "envs/pendulum/pendulum.h"

HWY_BEFORE_NAMESPACE();
namespace cipg {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Eq. 33 for lanes [0, count): x, v updated in place; thrust in {-1, 0, 1}; done = 1 at the goal.
void CarStep(const MountainCarParams& p, double* x, double* v, const double* thrust, double* done, int count) {
  const hn::ScalableTag<double> d;
  const auto gain = hn::Set(d, p.thrust_gain), gravity = hn::Set(d, p.gravity_term);
  const auto freq = hn::Set(d, p.hill_frequency), vmax = hn::Set(d, p.max_speed), vmin = hn::Neg(vmax);
  const auto xmin = hn::Set(d, p.min_position), xgoal = hn::Set(d, p.goal_position);
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0);
  const int n = static_cast<int>(hn::Lanes(d));
  for (int i = 0; i < count; i += n) {
    auto xi = hn::LoadU(d, x + i);
    auto vi = hn::LoadU(d, v + i);
    const auto a = hn::LoadU(d, thrust + i);
    // v' = clip(v + gain a - gravity cos(freq x)), then x' = clip(x + v'), v' = 0 at the left wall
    vi = hn::Sub(hn::Add(vi, hn::Mul(gain, a)), hn::Mul(gravity, hn::Cos(d, hn::Mul(freq, xi))));
    vi = hn::Min(hn::Max(vi, vmin), vmax);
    xi = hn::Min(hn::Max(hn::Add(xi, vi), xmin), xgoal);
    vi = hn::IfThenElse(hn::Eq(xi, xmin), zero, vi);
    hn::StoreU(xi, d, x + i);
    hn::StoreU(vi, d, v + i);
    hn::StoreU(hn::IfThenElse(hn::Ge(xi, xgoal), one, zero), d, done + i);
  }
}

// The pendulum's RK4 (envs/pendulum/pendulum.cc) on the state rows (theta, theta_dot, x, x_dot) under the
// held forces; done = 1 where |theta| > failure_angle afterwards.
void PendulumStep(const PendulumParams& p, double* theta, double* rate, double* x, double* x_dot,
                  const double* force, double* done, int count) {
  const hn::ScalableTag<double> d;
  using V = hn::Vec<decltype(d)>;
  // the constants of eq. 31 as the scalar model forms them once per control step
  const auto a = hn::Set(d, 1.0 / (p.pole_mass + p.cart_mass)), ml = hn::Set(d, p.pole_mass * p.half_length);
  const auto g = hn::Set(d, p.gravity), four_l_thirds = hn::Set(d, 4.0 * p.half_length / 3.0);
  const double h_scalar = p.dt / p.substeps;
  const auto h = hn::Set(d, h_scalar), half_h = hn::Set(d, h_scalar / 2), sixth_h = hn::Set(d, h_scalar / 6);
  const auto two = hn::Set(d, 2.0), limit = hn::Set(d, p.failure_angle);
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0);
  // derivative (theta_dot, theta_dd, x_dot, x_dd) of eq. 31 plus the cart, in the scalar operation order
  auto derivative = [&](V th, V td, V f, V& dd_theta, V& dd_x) {
    const V s = hn::Sin(d, th), c = hn::Cos(d, th);
    const V w2 = hn::Mul(td, td);
    const V a_ml = hn::Mul(a, ml);
    const V num = hn::Sub(hn::Sub(hn::Mul(g, s), hn::Mul(hn::Mul(hn::Mul(hn::Mul(a_ml, td), td), s), c)),
                          hn::Mul(hn::Mul(a, c), f));
    const V den = hn::Sub(four_l_thirds, hn::Mul(hn::Mul(a_ml, c), c));
    dd_theta = hn::Div(num, den);
    dd_x = hn::Mul(a, hn::Add(f, hn::Mul(ml, hn::Sub(hn::Mul(w2, s), hn::Mul(dd_theta, c)))));
  };
  const int n = static_cast<int>(hn::Lanes(d));
  for (int i = 0; i < count; i += n) {
    V th = hn::LoadU(d, theta + i), td = hn::LoadU(d, rate + i), px = hn::LoadU(d, x + i), vx = hn::LoadU(d, x_dot + i);
    const V f = hn::LoadU(d, force + i);
    for (int k = 0; k < p.substeps && !substep_interrupted(k); ++k) {
      V k1t, k1x, k2t, k2x, k3t, k3x, k4t, k4x;  // theta_dd and x_dd of each stage
      derivative(th, td, f, k1t, k1x);
      // stage states s + (h/2) k1 etc.; the theta and x components of k are td and vx of the stage
      const V th2 = hn::Add(th, hn::Mul(half_h, td)), td2 = hn::Add(td, hn::Mul(half_h, k1t));
      const V vx2 = hn::Add(vx, hn::Mul(half_h, k1x));
      derivative(th2, td2, f, k2t, k2x);
      const V th3 = hn::Add(th, hn::Mul(half_h, td2)), td3 = hn::Add(td, hn::Mul(half_h, k2t));
      const V vx3 = hn::Add(vx, hn::Mul(half_h, k2x));
      derivative(th3, td3, f, k3t, k3x);
      const V th4 = hn::Add(th, hn::Mul(h, td3)), td4 = hn::Add(td, hn::Mul(h, k3t));
      const V vx4 = hn::Add(vx, hn::Mul(h, k3x));
      derivative(th4, td4, f, k4t, k4x);
      // s += h/6 (k1 + 2 k2 + 2 k3 + k4), summed left to right
      auto combine = [&](V k1, V k2, V k3, V k4) {
        return hn::Mul(sixth_h, hn::Add(hn::Add(hn::Add(k1, hn::Mul(two, k2)), hn::Mul(two, k3)), k4));
      };
      th = hn::Add(th, combine(td, td2, td3, td4));
      td = hn::Add(td, combine(k1t, k2t, k3t, k4t));
      px = hn::Add(px, combine(vx, vx2, vx3, vx4));
      vx = hn::Add(vx, combine(k1x, k2x, k3x, k4x));
    }
    hn::StoreU(th, d, theta + i);
    hn::StoreU(td, d, rate + i);
    hn::StoreU(px, d, x + i);
    hn::StoreU(vx, d, x_dot + i);
    hn::StoreU(hn::IfThenElse(hn::Gt(hn::Abs(th), limit), one, zero), d, done + i);
  }
}

// One Gymnasium cart-pole step (envs/cartpole/cartpole.cc) on the rows (x, x_dot, theta, theta_dot); done = 1
// beyond the position or angle threshold.
void CartPoleStep(const CartPoleParams& p, double* x, double* x_dot, double* theta, double* rate,
                  const double* force, double* done, int count) {
  const hn::ScalableTag<double> d;
  using V = hn::Vec<decltype(d)>;
  const V total_mass = hn::Set(d, p.pole_mass + p.cart_mass), pml = hn::Set(d, p.pole_mass * p.half_length);
  const V g = hn::Set(d, p.gravity), l = hn::Set(d, p.half_length), m = hn::Set(d, p.pole_mass);
  const V four_thirds = hn::Set(d, 4.0 / 3.0), tau = hn::Set(d, p.tau);
  const V xt = hn::Set(d, p.x_threshold), tt = hn::Set(d, p.theta_threshold);
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
  const bool euler = p.integrator == CartPoleIntegrator::kEuler;
  const int n = static_cast<int>(hn::Lanes(d));
  for (int i = 0; i < count; i += n) {
    V px = hn::LoadU(d, x + i), vx = hn::LoadU(d, x_dot + i), th = hn::LoadU(d, theta + i), td = hn::LoadU(d, rate + i);
    const V f = hn::LoadU(d, force + i);
    const V c = hn::Cos(d, th), s = hn::Sin(d, th);
    const V temp = hn::Div(hn::Add(f, hn::Mul(hn::Mul(pml, hn::Mul(td, td)), s)), total_mass);
    const V theta_acc = hn::Div(hn::Sub(hn::Mul(g, s), hn::Mul(c, temp)),
                                hn::Mul(l, hn::Sub(four_thirds, hn::Div(hn::Mul(m, hn::Mul(c, c)), total_mass))));
    const V x_acc = hn::Sub(temp, hn::Div(hn::Mul(hn::Mul(pml, theta_acc), c), total_mass));
    if (euler) {
      px = hn::Add(px, hn::Mul(tau, vx));
      vx = hn::Add(vx, hn::Mul(tau, x_acc));
      th = hn::Add(th, hn::Mul(tau, td));
      td = hn::Add(td, hn::Mul(tau, theta_acc));
    } else {
      vx = hn::Add(vx, hn::Mul(tau, x_acc));
      px = hn::Add(px, hn::Mul(tau, vx));
      td = hn::Add(td, hn::Mul(tau, theta_acc));
      th = hn::Add(th, hn::Mul(tau, td));
    }
    hn::StoreU(px, d, x + i);
    hn::StoreU(vx, d, x_dot + i);
    hn::StoreU(th, d, theta + i);
    hn::StoreU(td, d, rate + i);
    const auto failed = hn::Or(hn::Or(hn::Lt(px, hn::Neg(xt)), hn::Gt(px, xt)), hn::Or(hn::Lt(th, hn::Neg(tt)), hn::Gt(th, tt)));
    hn::StoreU(hn::IfThenElse(failed, one, zero), d, done + i);
  }
}

// The instruction set this copy of the kernels was compiled for.
int64_t CompiledTarget() { return HWY_TARGET; }

}  // namespace HWY_NAMESPACE
}  // namespace cipg
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

#include <string>
#include <utility>
#include <vector>

#include "envs/batch_env.h"

namespace cipg {

HWY_EXPORT(CarStep);
HWY_EXPORT(PendulumStep);
HWY_EXPORT(CartPoleStep);
HWY_EXPORT(CompiledTarget);

std::string_view batch_simd_target() { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(CompiledTarget)()); }

namespace {

// State rows of `dim` components, each stride() long, plus one RNG and an input and a done row per
// lane: the storage shared by the SIMD batches.
class SoaBatch : public BatchEnvironment {
 protected:
  SoaBatch(EnvSpec spec, int capacity)
      : BatchEnvironment(std::move(spec), capacity),
        dim_(this->spec().state.dim()),
        rows_(static_cast<size_t>(dim_) * static_cast<size_t>(stride())),
        input_(static_cast<size_t>(stride())),
        done_(static_cast<size_t>(stride())),
        rngs_(static_cast<size_t>(capacity)) {}

 public:
  void get_lane_state(int lane, std::span<double> state) const override {
    for (int c = 0; c < dim_; ++c) state[static_cast<size_t>(c)] = rows_[at(c, lane)];
  }

 protected:
  double* row(int component) { return &rows_[at(component, 0)]; }
  const double* observation_row(int component) const override { return &rows_[at(component, 0)]; }
  void write_lane(int lane, std::span<const double> state) override {
    for (int c = 0; c < dim_; ++c) rows_[at(c, lane)] = state[static_cast<size_t>(c)];
  }
  void swap_model_lanes(int a, int b) override {
    for (int c = 0; c < dim_; ++c) std::swap(rows_[at(c, a)], rows_[at(c, b)]);
    std::swap(rngs_[static_cast<size_t>(a)], rngs_[static_cast<size_t>(b)]);
  }
  // Draws a start state with `sample` from the reseeded lane stream and writes it.
  template <class Sample>
  void start_with(int lane, uint64_t seed, Sample sample) {
    Rng& rng = rngs_[static_cast<size_t>(lane)];
    rng.reseed(seed);
    double state[8];
    sample(rng, std::span<double>(state, static_cast<size_t>(dim_)));
    write_lane(lane, std::span<const double>(state, static_cast<size_t>(dim_)));
  }
  // Copies done_ into the flags and sets each lane's reward from it.
  void finish(int count, double reward_if_done, double reward_otherwise) {
    for (size_t i = 0; i < static_cast<size_t>(count); ++i) {
      terminated_[i] = done_[i] != 0 ? 1 : 0;
      reward_[i] = terminated_[i] ? reward_if_done : reward_otherwise;
    }
  }
  size_t at(int component, int lane) const {
    return static_cast<size_t>(component) * static_cast<size_t>(stride()) + static_cast<size_t>(lane);
  }

  int dim_;
  std::vector<double> rows_;
  std::vector<double> input_;  // per-lane thrust or force of the step
  std::vector<double> done_;   // per-lane 1 on a terminal state
  std::vector<Rng> rngs_;
};

// What distinguishes the three models' batches: the spec, the start state, the per-lane input
// (thrust or force, noise included), the kernel over the state rows and the rewards.
struct CarModel {
  using Params = MountainCarParams;
  static EnvSpec spec(const Params& p) { return mountain_car_spec(p, "analytic"); }
  static void start(const Params& p, Rng& rng, std::span<double> s) { mountain_car_start_state(p, rng, s); }
  static double input(const Params&, int action, Rng&) { return action - 1.0; }
  static void kernel(const Params& p, double* const* rows, const double* in, double* done, int count) {
    HWY_DYNAMIC_DISPATCH(CarStep)(p, rows[0], rows[1], in, done, count);
  }
  static constexpr double kRewardDone = 1.0, kRewardOtherwise = 0.0;
};

struct PendulumModel {
  using Params = PendulumParams;
  static EnvSpec spec(const Params& p) { return pendulum_spec(p, "analytic"); }
  static void start(const Params& p, Rng& rng, std::span<double> s) { pendulum_start_state(p, rng, s); }
  static double input(const Params& p, int action, Rng& rng) { return pendulum_force(p, action, rng); }
  static void kernel(const Params& p, double* const* rows, const double* in, double* done, int count) {
    HWY_DYNAMIC_DISPATCH(PendulumStep)(p, rows[0], rows[1], rows[2], rows[3], in, done, count);
  }
  static constexpr double kRewardDone = -1.0, kRewardOtherwise = 0.0;
};

struct CartPoleModel {
  using Params = CartPoleParams;
  static EnvSpec spec(const Params& p) { return cartpole_spec(p, "analytic"); }
  static void start(const Params& p, Rng& rng, std::span<double> s) { cartpole_start_state(p, rng, s); }
  static double input(const Params& p, int action, Rng&) { return cartpole_force(p, action); }
  static void kernel(const Params& p, double* const* rows, const double* in, double* done, int count) {
    HWY_DYNAMIC_DISPATCH(CartPoleStep)(p, rows[0], rows[1], rows[2], rows[3], in, done, count);
  }
  static constexpr double kRewardDone = 1.0, kRewardOtherwise = 1.0;
};

template <class Model>
class ModelBatch final : public SoaBatch {
 public:
  ModelBatch(const typename Model::Params& p, int capacity) : SoaBatch(Model::spec(p), capacity), p_(p) {
    for (int c = 0; c < dim_ && c < 4; ++c) rows_ptr_[c] = row(c);
  }

 protected:
  void start_lane(int lane, uint64_t seed) override {
    start_with(lane, seed, [&](Rng& rng, std::span<double> s) { Model::start(p_, rng, s); });
  }
  void advance(int count, std::span<const int> actions) override {
    for (size_t i = 0; i < static_cast<size_t>(count); ++i) input_[i] = Model::input(p_, actions[i], rngs_[i]);
    Model::kernel(p_, rows_ptr_, input_.data(), done_.data(), count);
    finish(count, Model::kRewardDone, Model::kRewardOtherwise);
  }

 private:
  typename Model::Params p_;
  double* rows_ptr_[4] = {};
};

}  // namespace

std::unique_ptr<BatchEnvironment> make_simd_batch(const Environment& env, int capacity) {
  if (capacity < 1 || env.spec().backend != "analytic") return nullptr;
  if (const auto* car = dynamic_cast<const MountainCar*>(&env))
    return std::make_unique<ModelBatch<CarModel>>(car->params(), capacity);
  if (const auto* pendulum = dynamic_cast<const Pendulum*>(&env))
    return std::make_unique<ModelBatch<PendulumModel>>(pendulum->params(), capacity);
  if (const auto* cartpole = dynamic_cast<const CartPole*>(&env))
    return std::make_unique<ModelBatch<CartPoleModel>>(cartpole->params(), capacity);
  return nullptr;
}

}  // namespace cipg

#endif  // HWY_ONCE
