# Environments: the interface, the analytic reference models and the registry. No algorithm, no GL.
add_library(cipg_envs STATIC scene.cc environment.cc chain_walk.cc pendulum.cc mountain_car.cc registry.cc env_text.cc)
target_link_libraries(cipg_envs PUBLIC cipg_core Eigen3::Eigen)
