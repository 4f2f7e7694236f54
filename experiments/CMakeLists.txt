# The run engine: experiments and their runs, the thread pool's scheduling, job folders and
# resume, statistics, figures, and the result files (run records, tables, configs, policy
# files). Built on envs/, algorithms/ and the task table; names no task.
add_library(cipg_experiments STATIC rollout.cc stats.cc metrics.cc budget.cc experiment.cc runner.cc plot.cc jobs.cc
                                    run_records.cc tables.cc config_file.cc policy_file.cc live_metrics.cc headline.cc compare.cc)
# Installed: experiments, their runs and job folders (docs/library.md). Not installed: the command
# line's plumbing (budget, compare, config_file, headline, live_metrics, metrics, plot, policy_file,
# results_io, result_json, rollout, run_records, stats, tables).
cipg_library(cipg_experiments experiments HEADERS experiment.h runner.h jobs.h)
# nlohmann/json is header-only and used in .cc files only; toml++ may be a compiled library, so it
# stays a link-only dependency of the installed library (found again by cipgConfig.cmake).
target_link_libraries(cipg_experiments PUBLIC cipg_tasks Threads::Threads
                                       PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> tomlplusplus::tomlplusplus)
