// batch_simd_target() (envs/batch_env.h): the instruction set Highway's dynamic dispatch picks for
// the SIMD kernels of envs/<problem>/<problem>_batch.cc on this machine.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "envs/simd_target.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace cipg {
namespace HWY_NAMESPACE {

// The instruction set this copy was compiled for.
int64_t CompiledTarget() { return HWY_TARGET; }

}  // namespace HWY_NAMESPACE
}  // namespace cipg
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

#include "envs/batch_env.h"

namespace cipg {

HWY_EXPORT(CompiledTarget);

std::string_view batch_simd_target() { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(CompiledTarget)()); }

}  // namespace cipg

#endif  // HWY_ONCE
