// The analytic Gymnasium cart-pole's SIMD kernel (envs/simd_batch.h), compiled once per instruction set by Highway's
// foreach_target and chosen at run time (HWY_DYNAMIC_DISPATCH), so a binary built for plain x86-64
// still uses AVX2 where the CPU has it. It repeats the scalar model's floating-point operations in
// the same order, with separate multiplies and adds (no fused multiply-add, as -ffp-contract=off
// compiles the scalar model), and takes every constant from the parameter struct; the only
// difference from the scalar model is Highway's vectorised sin and cos in place of libm's (at most
// 3 ulp each). The tail of a row is computed in full vectors (rows are padded), so a lane's result
// does not depend on the batch size or on its lane index.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "envs/cartpole/cartpole_batch.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "envs/cartpole/cartpole.h"

HWY_BEFORE_NAMESPACE();
namespace cipg {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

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

}  // namespace HWY_NAMESPACE
}  // namespace cipg
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace cipg {

HWY_EXPORT(CartPoleStep);

void cartpole_batch_step(const CartPoleParams& p, double* const* rows, const double* input, double* done, int count) {
  HWY_DYNAMIC_DISPATCH(CartPoleStep)(p, rows[0], rows[1], rows[2], rows[3], input, done, count);
}

}  // namespace cipg

#endif  // HWY_ONCE
