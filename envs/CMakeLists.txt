# Environments: the interface, the registry, the batch engine and one folder per problem
# (envs/<problem>/: its analytic reference model) in cipg_envs (Eigen only); the physics backends,
# one library per engine, in envs/bullet/ and envs/box2d/. No algorithm, no GL.
#
# Each physics backend library links its engine PRIVATE: the engine's include paths and
# definitions (BT_USE_DOUBLE_PRECISION) reach only its .cc files, and the engine libraries reach
# its consumers as link-only dependencies. Imported targets' include directories are SYSTEM
# includes, so engine headers do not trip -Werror. A backend library adds its environments to the
# registry when its register_*_environments() is called (envs/bullet/registry.h,
# envs/box2d/registry.h): a static library's self-registering object would be dropped by the linker.
add_library(cipg_envs STATIC scene.cc environment.cc registry.cc env_text.cc batch_env.cc batch_analytic.cc
                             chain_walk/chain_walk.cc pendulum/pendulum.cc mountain_car/mountain_car.cc
                             cartpole/cartpole.cc acrobot/acrobot.cc)
cipg_library(cipg_envs envs HEADERS environment.h scene.h registry.h env_text.h batch_env.h
                                    chain_walk/chain_walk.h pendulum/pendulum.h mountain_car/mountain_car.h
                                    cartpole/cartpole.h acrobot/acrobot.h)
# Highway stays inside batch_analytic.cc (no installed header includes it)
target_link_libraries(cipg_envs PUBLIC cipg_core Eigen3::Eigen PRIVATE hwy::hwy)

add_subdirectory(bullet)
add_subdirectory(box2d)

# cipg's own executables, tests and benchmarks link this object (not exported): it registers both
# physics backends before main, so they see every (environment, backend) pair as before the split.
add_library(cipg_all_backends OBJECT register_all_backends.cc)
target_link_libraries(cipg_all_backends PUBLIC cipg_envs_bullet cipg_envs_box2d PRIVATE cipg_options)
