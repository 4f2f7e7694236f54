# Experiments: rollouts, runs, the paper's reproduction, reports and plots, built on envs/ and algorithms/.
add_library(cipg_experiments STATIC rollout.cc stats.cc experiment.cc runner.cc results_io.cc plot.cc jobs.cc fig2.cc reproduce.cc report.cc)
target_link_libraries(cipg_experiments PUBLIC cipg_algorithms Threads::Threads
                                       PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
