#pragma once
// The Bullet backends of the environment registry (library cipg::envs_bullet). They are not
// registered by the analytic library (cipg::envs): a program that links cipg::envs_bullet calls
// register_bullet_environments() once at the start of main, before it looks environments up. The
// function is generated from the problem list of envs/bullet/CMakeLists.txt (cipg_backend_registry).

namespace cipg {

/// Registers (pendulum, bullet), (cartpole, bullet) and (acrobot, bullet) with make_environment
/// (envs/registry.h), each listed beside the other backends of its id. Calling it again does nothing.
void register_bullet_environments();

}  // namespace cipg
