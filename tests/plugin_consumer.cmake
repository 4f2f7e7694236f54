# The plug-in consumer test (CTest "Consumer.PluginExample", label "consumer"): examples/plugin/
# as a newcomer builds and runs it, through the installed package only.
#   cmake -DBUILD_DIR=<cipg build> -DSOURCE_DIR=<repository> -DWORK_DIR=<scratch> -DGENERATOR=<gen>
#         -DCXX=<compiler> -P tests/plugin_consumer.cmake
# 1. installs the build into WORK_DIR/prefix;
# 2. configures and builds examples/plugin/ against it (find_package(cipg COMPONENTS plugin));
# 3. the installed `cipg --plugin` lists, runs and compares the plug-in's algorithm against
#    cipg-rrc on the plug-in's task, and renders the plug-in's (non-Gibbs) policy.
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR GENERATOR CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "plugin_consumer.cmake needs -D${v}=...")
  endif()
endforeach()

# Runs a command; fails the test with its output unless it exits 0 (and prints MATCH when given).
function(expect name)
  cmake_parse_arguments(ARG "" "MATCH" "COMMAND" ${ARGN})
  execute_process(COMMAND ${ARG_COMMAND} WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "plug-in consumer test: '${name}' failed (exit ${rc}): ${ARG_COMMAND}\n${out}\n${err}")
  endif()
  if(ARG_MATCH AND NOT out MATCHES "${ARG_MATCH}")
    message(FATAL_ERROR "plug-in consumer test: '${name}' printed no '${ARG_MATCH}':\n${out}")
  endif()
  message(STATUS "${name}: ok")
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
set(cipg "${prefix}/bin/cipg")
expect("install" COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
expect("configure examples/plugin" COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples/plugin" -B "${WORK_DIR}/build"
       -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX}" "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release)
expect("build examples/plugin" COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}/build")
set(plugin "${WORK_DIR}/build/libcipg_example_plugin.so")
expect("cipg --plugin algorithms" COMMAND "${cipg}" --plugin "${plugin}" algorithms --algorithm random-search
       MATCH "search_sigma = 0.5")
expect("cipg --plugin run random-search" COMMAND "${cipg}" --plugin "${plugin}" run --env puck --algorithm random-search
       -s search_sigma=0.4 --runs 3 --iterations 4 -q -o "${WORK_DIR}/search" MATCH "puck-analytic-random-search")
expect("cipg --plugin run cipg-rrc" COMMAND "${cipg}" --plugin "${plugin}" run --env puck --algorithm cipg-rrc --runs 3
       --iterations 4 -q -o "${WORK_DIR}/rrc" MATCH "puck-analytic-cipg-rrc")
expect("cipg --plugin compare" COMMAND "${cipg}" --plugin "${plugin}" compare "${WORK_DIR}/search" "${WORK_DIR}/rrc"
       -o "${WORK_DIR}/compare" MATCH "random-search.*cipg-rrc")
foreach(f compare.md final.csv improvement.csv)
  if(NOT EXISTS "${WORK_DIR}/compare/${f}")
    message(FATAL_ERROR "plug-in consumer test: cipg compare wrote no ${f}")
  endif()
endforeach()
expect("cipg --plugin render" COMMAND "${cipg}" --plugin "${plugin}" render --env puck
       --policy "${WORK_DIR}/search/policies/run_000.json" --width 64 --height 48 --max-frames 10 -q
       -o "${WORK_DIR}/puck.gif")
message(STATUS "plug-in consumer test: every step passed")
