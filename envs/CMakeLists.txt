# Environments: the interface, the analytic reference models and the registry (cipg_envs, Eigen
# only), and the physics backends, one library per engine. No algorithm, no GL.
#
# Each physics backend library links its engine PRIVATE: the engine's include paths and
# definitions (BT_USE_DOUBLE_PRECISION) reach only its .cc files, and the engine libraries reach
# its consumers as link-only dependencies. Imported targets' include directories are SYSTEM
# includes, so engine headers do not trip -Werror. A backend library adds its environments to the
# registry when its register_*_environments() is called (envs/bullet_registry.h,
# envs/box2d_registry.h): a static library's self-registering object would be dropped by the linker.
add_library(cipg_envs STATIC scene.cc environment.cc chain_walk.cc pendulum.cc mountain_car.cc cartpole.cc acrobot.cc
                             registry.cc env_text.cc batch_env.cc batch_analytic.cc)
cipg_library(cipg_envs envs HEADERS environment.h scene.h chain_walk.h pendulum.h mountain_car.h cartpole.h acrobot.h
                                    registry.h env_text.h batch_env.h)
# Highway stays inside batch_analytic.cc (no installed header includes it)
target_link_libraries(cipg_envs PUBLIC cipg_core Eigen3::Eigen PRIVATE hwy::hwy)

# Not installed: bullet_engines.h (the Bullet worlds behind the three backends).
add_library(cipg_envs_bullet STATIC bullet_engines.cc bullet_pendulum.cc bullet_cartpole.cc bullet_acrobot.cc
                                    bullet_registry.cc)
cipg_library(cipg_envs_bullet envs_bullet HEADERS bullet_pendulum.h bullet_cartpole.h bullet_acrobot.h bullet_registry.h)
target_link_libraries(cipg_envs_bullet PUBLIC cipg_envs PRIVATE PkgConfig::BULLET)

add_library(cipg_envs_box2d STATIC box2d_mountain_car.cc box2d_registry.cc)
cipg_library(cipg_envs_box2d envs_box2d HEADERS box2d_mountain_car.h box2d_registry.h)
target_link_libraries(cipg_envs_box2d PUBLIC cipg_envs PRIVATE box2d::box2d)

# cipg's own executables, tests and benchmarks link this object (not exported): it registers both
# physics backends before main, so they see every (environment, backend) pair as before the split.
add_library(cipg_all_backends OBJECT register_all_backends.cc)
target_link_libraries(cipg_all_backends PUBLIC cipg_envs_bullet cipg_envs_box2d PRIVATE cipg_options)
