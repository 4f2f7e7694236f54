# Environments: the interface, the analytic reference models, the physics backends and the registry.
# No algorithm, no GL.
#
# Each physics backend is an object library of its one source file, linked PRIVATE to its engine:
# the engine's include paths and definitions (BT_USE_DOUBLE_PRECISION) reach only that file, and
# the engine libraries reach cipg_envs and its consumers as link-only dependencies. Imported
# targets' include directories are SYSTEM includes, so engine headers do not trip -Werror.
add_library(cipg_envs_bullet OBJECT bullet_engines.cc bullet_pendulum.cc bullet_cartpole.cc bullet_acrobot.cc)
target_link_libraries(cipg_envs_bullet PRIVATE cipg_core PkgConfig::BULLET)

add_library(cipg_envs_box2d OBJECT box2d_mountain_car.cc)
target_link_libraries(cipg_envs_box2d PRIVATE cipg_core box2d::box2d)

add_library(cipg_envs STATIC scene.cc environment.cc chain_walk.cc pendulum.cc mountain_car.cc cartpole.cc acrobot.cc registry.cc env_text.cc)
target_link_libraries(cipg_envs PUBLIC cipg_core Eigen3::Eigen PRIVATE cipg_envs_bullet cipg_envs_box2d)
