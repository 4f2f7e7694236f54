# The Bullet backends (cipg::envs_bullet). The problems with a Bullet backend, in listing order:
# each is envs/bullet/<problem>.{h,cc} (its Bullet dynamics and its register_bullet_<problem>(),
# which register_bullet_environments() calls). engines.{h,cc} hold the Bullet worlds behind them.
# Installed: registry.h only (the backends are built through the registry; no Bullet type leaves
# engines.cc).
set(problems pendulum cartpole acrobot)

cipg_backend_registry(${CMAKE_CURRENT_BINARY_DIR}/registrations.cc bullet ${problems})
list(TRANSFORM problems APPEND .cc OUTPUT_VARIABLE sources)
add_library(cipg_envs_bullet STATIC engines.cc ${sources} ${CMAKE_CURRENT_BINARY_DIR}/registrations.cc)
cipg_library(cipg_envs_bullet envs_bullet HEADERS registry.h)
target_link_libraries(cipg_envs_bullet PUBLIC cipg_envs PRIVATE PkgConfig::BULLET)
