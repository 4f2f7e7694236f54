# Experiments: rollouts, runs, the paper's reproduction, reports and plots, built on envs/ and algorithms/.
add_library(cipg_experiments STATIC rollout.cc)
target_link_libraries(cipg_experiments PUBLIC cipg_envs)
