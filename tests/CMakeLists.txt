find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# One executable per area keeps rebuilds small; every test is discovered into CTest.
function(cipg_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # cipg_all_backends: every physics backend registered before main, as in the cipg executable
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} cipg_all_backends cipg_options GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE CIPG_EXE="$<TARGET_FILE:cipg>"
                                             CIPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

cipg_test(test_core SOURCES test_params.cc LIBS cipg_core)
cipg_test(test_envs SOURCES test_env_contract.cc test_chain_walk.cc test_pendulum.cc test_mountain_car.cc
          LIBS cipg_envs)
cipg_test(test_gym_classic SOURCES test_gym_classic.cc LIBS cipg_envs)
# Parity of the physics backends with the analytic models; alloc_counter.cc counts the process's
# heap allocations (it interposes malloc), so it lives in this executable only.
cipg_test(test_physics SOURCES test_physics_parity.cc alloc_counter.cc LIBS cipg_envs)
cipg_test(test_gym_parity SOURCES test_gym_parity.cc LIBS cipg_envs)
cipg_test(test_cli SOURCES test_cli.cc cli_harness.cc LIBS cipg_envs)
add_dependencies(test_cli cipg)
# What the executable tells its user: progress, live metrics, headline, help text, seeds, defaults.
cipg_test(test_cli_output SOURCES test_cli_output.cc cli_harness.cc LIBS cipg_experiments nlohmann_json::nlohmann_json)
add_dependencies(test_cli_output cipg)
cipg_test(test_algorithms SOURCES test_critics.cc test_actor_critic.cc test_statistical_parity.cc test_features.cc LIBS cipg_experiments)
# The batched environments, features, policy and evaluation engine against their scalar forms; the
# per-instruction-set checks drive Highway's dispatch directly; alloc_counter.cc counts allocations.
cipg_test(test_batch SOURCES test_batch_envs.cc test_batch_evaluation.cc alloc_counter.cc LIBS cipg_tasks hwy::hwy)
cipg_test(test_stats SOURCES test_stats.cc LIBS cipg_experiments)
cipg_test(test_plot SOURCES test_plot.cc LIBS cipg_experiments)
cipg_test(test_experiments SOURCES test_experiments.cc cli_harness.cc LIBS cipg_paper)
add_dependencies(test_experiments cipg)
cipg_test(test_gallery SOURCES test_gallery.cc cli_harness.cc LIBS cipg_core)
add_dependencies(test_gallery cipg)
# GCC 12 reports a false maybe-uninitialized inside <regex> (std::function in its NFA states) at
# -O2 with the sanitizers; these two tests match output with std::regex.
if(CIPG_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(test_cli_output.cc test_gallery.cc PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
# The user's view: a toy environment, task and algorithm registered from outside the library.
cipg_test(test_user_view SOURCES test_user_view.cc cli_harness.cc LIBS cipg_experiments)
cipg_test(test_budget SOURCES test_budget.cc cli_harness.cc LIBS cipg_experiments)
add_dependencies(test_budget cipg)
cipg_test(test_reliability SOURCES test_reliability.cc cli_harness.cc LIBS cipg_core)
add_dependencies(test_reliability cipg)
cipg_test(test_reliability_input SOURCES test_reliability_input.cc cli_harness.cc LIBS cipg_experiments)
add_dependencies(test_reliability_input cipg)
cipg_test(test_reliability_signals SOURCES test_reliability_signals.cc cli_harness.cc LIBS cipg_core)
add_dependencies(test_reliability_signals cipg)
cipg_test(test_reliability_io SOURCES test_reliability_io.cc cli_harness.cc LIBS cipg_core)
add_dependencies(test_reliability_io cipg)
cipg_test(test_reliability_security SOURCES test_reliability_security.cc cli_harness.cc LIBS cipg_core)
add_dependencies(test_reliability_security cipg)
cipg_test(test_reliability_envs SOURCES test_reliability_envs.cc cli_harness.cc LIBS cipg_experiments)
add_dependencies(test_reliability_envs cipg)
cipg_test(test_reliability_fork SOURCES test_reliability_fork.cc LIBS cipg_render)
cipg_test(test_reliability_folders SOURCES test_reliability_folders.cc cli_harness.cc LIBS cipg_experiments)
add_dependencies(test_reliability_folders cipg)
cipg_test(test_sweep SOURCES test_sweep.cc cli_harness.cc LIBS cipg_sweep)
add_dependencies(test_sweep cipg)
cipg_test(test_render SOURCES test_render.cc test_cli_render.cc cli_harness.cc LIBS cipg_render PkgConfig::FFMPEG)
add_dependencies(test_render cipg)
cipg_test(test_render_alloc SOURCES test_render_alloc.cc cli_harness.cc LIBS cipg_render)
# The allocation counter interposes malloc, so the hot-loop checks have an executable of their own.
cipg_test(test_hot_loops SOURCES test_hot_loops.cc alloc_counter.cc LIBS cipg_tasks)

# The Python package's pytest suite (docs/python.md), one CTest entry per file so that ctest -j
# spreads them; PYTHONPATH is the build tree's package, CIPG_EXE the executable the trajectory
# test compares with.
if(TARGET cipg_python)
  file(GLOB CIPG_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file ${CIPG_PYTEST_FILES})
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME Python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(Python.${name} PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT
                         "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CIPG_EXE=$<TARGET_FILE:cipg>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

# The consumer: installs this build into a scratch prefix, builds examples/ against it as a
# separate project and runs them, compiles every installed header, and builds the analytic
# example with the engines' and the renderer's dependencies hidden (tests/consumer/run.cmake).
# Not under the sanitizers or libFuzzer: their runtime flags are PRIVATE and do not reach a consumer.
if(NOT CIPG_SANITIZE AND NOT CIPG_FUZZ)
  add_test(NAME Consumer.InstalledPackage
           COMMAND "${CMAKE_COMMAND}" -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -DGENERATOR=${CMAKE_GENERATOR}
                   -DCXX=${CMAKE_CXX_COMPILER} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake")
  set_tests_properties(Consumer.InstalledPackage PROPERTIES LABELS consumer TIMEOUT 600 RUN_SERIAL FALSE)
endif()
