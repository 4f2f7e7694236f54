# The `cipg` executable (the paper's experiments, figures and tables) and the Google Benchmark suite.
add_executable(cipg cipg/main.cc cipg/cmd_envs.cc cipg/cmd_rollout.cc)
target_link_libraries(cipg PRIVATE cipg_experiments CLI11::CLI11)
