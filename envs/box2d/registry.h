#pragma once
// The Box2D backend of the environment registry (library cipg::envs_box2d). It is not registered
// by the analytic library (cipg::envs): a program that links cipg::envs_box2d calls
// register_box2d_environments() once at the start of main, before it looks environments up. The
// function is generated from the problem list of envs/box2d/CMakeLists.txt (cipg_backend_registry).

namespace cipg {

/// Registers (mountain_car, box2d) with make_environment (envs/registry.h), listed beside the other
/// backends of its id. Calling it again does nothing.
void register_box2d_environments();

}  // namespace cipg
