# The Google Benchmark suite, the soak run, the peer comparisons and benchmarks/run (the `cipg`
# executable is in cli/).
if(CIPG_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
  # One Google Benchmark executable; each area adds its file here.
  add_executable(cipg_bench micro/bench_envs.cc micro/bench_critics.cc micro/bench_algorithms.cc micro/bench_render.cc
                            micro/bench_batch.cc)
  target_link_libraries(cipg_bench PRIVATE cipg_experiments cipg_render cipg_all_backends cipg_options benchmark::benchmark_main)
  # long-run soak (a benchmark, not a test): cipg_soak --steps 10000000
  add_executable(cipg_soak soak.cc)
  target_link_libraries(cipg_soak PRIVATE cipg_envs cipg_all_backends cipg_options)
endif()
# The coverage simulation of the 95% intervals behind docs/statistics.md (scripts/generate_docs.sh
# runs it into docs/generated/coverage.md): always built, it needs only the statistics.
add_executable(cipg_stats_coverage stats_coverage.cc)
target_link_libraries(cipg_stats_coverage PRIVATE cipg_experiments cipg_options)
