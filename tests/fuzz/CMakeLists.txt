# libFuzzer targets (clang only): cmake --preset fuzz && cmake --build --preset fuzz, then
# ./build-fuzz/bin/fuzz_config -max_total_time=60 tests/fuzz/corpus/config (see .ci/run).
foreach(target fuzz_config fuzz_state_actions fuzz_policy)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE cipg_experiments cipg_all_backends cipg_options)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# sweep files (sweeps/plan.cc): corpus tests/fuzz/corpus/sweep
add_executable(fuzz_sweep fuzz_sweep.cc)
target_link_libraries(fuzz_sweep PRIVATE cipg_sweep cipg_all_backends cipg_options)
target_link_options(fuzz_sweep PRIVATE -fsanitize=fuzzer)
