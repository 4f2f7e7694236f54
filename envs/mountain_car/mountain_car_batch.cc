// The analytic mountain car's SIMD kernel (envs/simd_batch.h), compiled once per instruction set by Highway's
// foreach_target and chosen at run time (HWY_DYNAMIC_DISPATCH), so a binary built for plain x86-64
// still uses AVX2 where the CPU has it. It repeats the scalar model's floating-point operations in
// the same order, with separate multiplies and adds (no fused multiply-add, as -ffp-contract=off
// compiles the scalar model), and takes every constant from the parameter struct; the only
// difference from the scalar model is Highway's vectorised sin and cos in place of libm's (at most
// 3 ulp each). The tail of a row is computed in full vectors (rows are padded), so a lane's result
// does not depend on the batch size or on its lane index.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "envs/mountain_car/mountain_car_batch.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "envs/mountain_car/mountain_car.h"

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

}  // namespace HWY_NAMESPACE
}  // namespace cipg
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace cipg {

HWY_EXPORT(CarStep);

void mountain_car_batch_step(const MountainCarParams& p, double* const* rows, const double* input, double* done, int count) {
  HWY_DYNAMIC_DISPATCH(CarStep)(p, rows[0], rows[1], input, done, count);
}

}  // namespace cipg

#endif  // HWY_ONCE
