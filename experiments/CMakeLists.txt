# The run engine: experiments and their runs, the thread pool's scheduling, job folders and
# resume, statistics, figures, and the result files (run records, tables, configuration, policy
# files). Built on envs/, algorithms/ and the task table; names no task.
add_library(cipg_experiments STATIC rollout.cc stats.cc metrics.cc budget.cc experiment.cc runner.cc plot.cc jobs.cc
                                    run_records.cc tables.cc config_file.cc policy_file.cc)
target_link_libraries(cipg_experiments PUBLIC cipg_tasks Threads::Threads
                                       PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
