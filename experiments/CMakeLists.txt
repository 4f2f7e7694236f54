# The run engine: experiments and their runs, the thread pool's scheduling, job folders and
# resume, statistics, figures, and the result files (run records, tables, configs, policy
# files). Built on envs/, algorithms/ and the task table; names no task.
add_library(cipg_experiments STATIC rollout.cc stats.cc metrics.cc budget.cc experiment.cc runner.cc plot.cc jobs.cc
                                    run_records.cc tables.cc config_file.cc policy_file.cc live_metrics.cc headline.cc compare.cc)
# Not installed: result_json.h (nlohmann/json helpers of the result files).
cipg_library(cipg_experiments experiments
             HEADERS rollout.h stats.h metrics.h budget.h experiment.h runner.h plot.h jobs.h run_records.h tables.h
                     config_file.h policy_file.h results_io.h live_metrics.h headline.h compare.h)
# nlohmann/json is header-only and used in .cc files only; toml++ may be a compiled library, so it
# stays a link-only dependency of the installed library (found again by cipgConfig.cmake).
target_link_libraries(cipg_experiments PUBLIC cipg_tasks Threads::Threads
                                       PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> tomlplusplus::tomlplusplus)
