// Linked as an object file (CMake target cipg_all_backends) into cipg's own executables, tests and
// benchmarks: registers every physics backend before main, so they see the registry they always
// had. Library users call register_bullet_environments() / register_box2d_environments() instead.
#include "envs/box2d/registry.h"
#include "envs/bullet/registry.h"

namespace {
[[maybe_unused]] const bool registered = [] {
  cipg::register_bullet_environments();
  cipg::register_box2d_environments();
  return true;
}();
}  // namespace
