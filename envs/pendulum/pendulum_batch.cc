// The analytic pendulum's SIMD kernel (envs/simd_batch.h), compiled once per instruction set by Highway's
// foreach_target and chosen at run time (HWY_DYNAMIC_DISPATCH), so a binary built for plain x86-64
// still uses AVX2 where the CPU has it. It repeats the scalar model's floating-point operations in
// the same order, with separate multiplies and adds (no fused multiply-add, as -ffp-contract=off
// compiles the scalar model), and takes every constant from the parameter struct; the only
// difference from the scalar model is Highway's vectorised sin and cos in place of libm's (at most
// 3 ulp each). The tail of a row is computed in full vectors (rows are padded), so a lane's result
// does not depend on the batch size or on its lane index.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "envs/pendulum/pendulum_batch.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "core/interrupt.h"
#include "envs/pendulum/pendulum.h"

HWY_BEFORE_NAMESPACE();
namespace cipg {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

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

}  // namespace HWY_NAMESPACE
}  // namespace cipg
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace cipg {

HWY_EXPORT(PendulumStep);

void pendulum_batch_step(const PendulumParams& p, double* const* rows, const double* input, double* done, int count) {
  HWY_DYNAMIC_DISPATCH(PendulumStep)(p, rows[0], rows[1], rows[2], rows[3], input, done, count);
}

}  // namespace cipg

#endif  // HWY_ONCE
