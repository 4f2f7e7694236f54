# The consumer test (CTest "Consumer.InstalledPackage", label "consumer"): cipg used as a library.
#   cmake -DBUILD_DIR=<cipg build> -DSOURCE_DIR=<repository> -DWORK_DIR=<scratch> -DGENERATOR=<gen>
#         -DCXX=<compiler> [-DMAKE_PROGRAM=<ninja>] -P tests/consumer/run.cmake
# 1. installs the build into WORK_DIR/prefix (cmake --install, as a user would);
# 2. configures, builds and runs examples/ against it, as a separate project;
# 3. compiles every installed public header against the installed package (headers/);
# 4. configures and builds examples/ with CIPG_EXAMPLES_ANALYTIC_ONLY=ON (find_package(cipg
#    COMPONENTS envs algorithms)) while pkg-config finds nothing (so no Bullet, OSMesa, FFmpeg)
#    and find_package(box2d) and find_package(PNG) are disabled: a dependency of an engine or of the
#    renderer leaking into cipg::envs or cipg::algorithms fails this configure;
# 5. builds and runs examples/analytic_critic.cc through pkg-config alone (cipg.pc), as
#    docs/library.md shows.
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR GENERATOR CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run.cmake needs -D${v}=...")
  endif()
endforeach()

function(step name)
  cmake_parse_arguments(ARG "" "WORKING_DIRECTORY" "COMMAND" ${ARGN})
  if(NOT ARG_WORKING_DIRECTORY)
    set(ARG_WORKING_DIRECTORY "${WORK_DIR}")
  endif()
  string(TIMESTAMP t0 "%s")
  execute_process(COMMAND ${ARG_COMMAND} WORKING_DIRECTORY "${ARG_WORKING_DIRECTORY}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(TIMESTAMP t1 "%s")
  math(EXPR dt "${t1} - ${t0}")
  if(NOT rc EQUAL 0)
    message("---- ${name}: ${ARG_COMMAND}\n${out}\n${err}")
    message(FATAL_ERROR "consumer test: '${name}' failed (exit ${rc})")
  endif()
  message(STATUS "${name}: ok (${dt} s)")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}/no-pkg-config")
set(prefix "${WORK_DIR}/prefix")

# 1. install
step("install" COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
# internals (docs/library.md, "Not installed"): one of each kind
foreach(internal core/toml_text.h core/io.h core/thread_pool.h experiments/result_json.h experiments/config_file.h
                 experiments/stats.h envs/env_text.h envs/bullet/engines.h envs/bullet/pendulum.h envs/box2d/mountain_car.h
                 tasks/task_table.h render/font.h render/stroke_font.h render/tessellator.h cli/commands.h)
  if(EXISTS "${prefix}/include/cipg/${internal}")
    message(FATAL_ERROR "consumer test: the internal header ${internal} is installed")
  endif()
endforeach()
file(GLOB_RECURSE installed_headers "${prefix}/include/cipg/*.h")
list(LENGTH installed_headers installed_count)
message(STATUS "installed headers: ${installed_count}")
file(READ "${SOURCE_DIR}/docs/library.md" library_md)
if(NOT library_md MATCHES "umbrella headers \\(([0-9]+) files;" OR NOT CMAKE_MATCH_1 EQUAL installed_count)
  message(FATAL_ERROR "consumer test: ${installed_count} headers are installed; docs/library.md says '${CMAKE_MATCH_1}'")
endif()
foreach(f include/cipg/envs/environment.h include/cipg/envs.h include/cipg/algorithms.h include/cipg/core.h lib/cmake/cipg/cipgConfig.cmake lib/cmake/cipg/cipgConfigVersion.cmake
          bin/cipg)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "consumer test: ${f} is not installed")
  endif()
endforeach()
set(common -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX}" "-DCMAKE_PREFIX_PATH=${prefix}")

# 2. the examples, every component
step("configure examples" COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples" -B "${WORK_DIR}/examples"
     ${common} -DCMAKE_BUILD_TYPE=Release)
step("build examples" COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}/examples" -j 2)
step("run analytic_critic" COMMAND "${WORK_DIR}/examples/analytic_critic")
step("run random_agent" COMMAND "${WORK_DIR}/examples/random_agent")
foreach(pair "chain +analytic" "pendulum +bullet" "mountain_car +box2d" "acrobot +bullet")
  string(REPLACE " +" ";" pair "${pair}")
  list(GET pair 0 id)
  list(GET pair 1 backend)
  if(NOT step_output MATCHES "${id} +${backend} +[0-9]+ steps")
    message(FATAL_ERROR "consumer test: random_agent did not run ${id} (${backend}):\n${step_output}")
  endif()
endforeach()
step("run cartpole_critic" COMMAND "${WORK_DIR}/examples/cartpole_critic")
step("run record_video" COMMAND "${WORK_DIR}/examples/record_video" "${WORK_DIR}/episode.mp4")
file(SIZE "${WORK_DIR}/episode.mp4" video_bytes)
if(video_bytes LESS 1000)
  message(FATAL_ERROR "consumer test: record_video wrote ${video_bytes} bytes")
endif()

# 3. every installed header on its own include paths
step("configure headers" COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/tests/consumer/headers" -B "${WORK_DIR}/headers"
     ${common})
step("build headers" COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}/headers")

# 4. the analytic core without the engines' and the renderer's dependencies on the search paths
step("configure analytic-only examples (no pkg-config modules, no box2d, no PNG)"
     COMMAND "${CMAKE_COMMAND}" -E env "PKG_CONFIG_LIBDIR=${WORK_DIR}/no-pkg-config" "PKG_CONFIG_PATH="
             "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples" -B "${WORK_DIR}/analytic" ${common}
             -DCIPG_EXAMPLES_ANALYTIC_ONLY=ON -DCMAKE_DISABLE_FIND_PACKAGE_box2d=ON -DCMAKE_DISABLE_FIND_PACKAGE_PNG=ON
             -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON)
step("build analytic-only examples" COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}/analytic")
if(GENERATOR MATCHES "Ninja" AND MAKE_PROGRAM)
  # what analytic_critic links: the cipg libraries, Eigen is header-only, nothing of the engines
  step("link line of analytic_critic" COMMAND "${MAKE_PROGRAM}" -C "${WORK_DIR}/analytic" -t commands analytic_critic)
  if(step_output MATCHES "(Bullet|box2d|OSMesa|avcodec|libpng|libmpi)")
    message(FATAL_ERROR "consumer test: analytic_critic links ${CMAKE_MATCH_1}:\n${step_output}")
  endif()
endif()
step("run analytic-only analytic_critic" COMMAND "${WORK_DIR}/analytic/analytic_critic")

# pkg-config file of the analytic core
find_program(PKG_CONFIG_EXECUTABLE pkg-config)
if(PKG_CONFIG_EXECUTABLE)
  step("pkg-config cipg" COMMAND "${CMAKE_COMMAND}" -E env "PKG_CONFIG_PATH=${prefix}/lib/pkgconfig"
                                 "${PKG_CONFIG_EXECUTABLE}" --cflags --libs cipg)
  string(FIND "${step_output}" "/include/cipg" has_include)
  string(FIND "${step_output}" "-lcipg_envs" has_lib)
  if(has_include EQUAL -1 OR has_lib EQUAL -1)
    message(FATAL_ERROR "consumer test: pkg-config cipg gives '${step_output}'")
  endif()
  # 5. docs/library.md's pkg-config command, no CMake: analytic_critic compiled, linked (the static
  #    libraries' own dependencies, Highway included, must come from cipg.pc) and run
  string(STRIP "${step_output}" pc_flags)
  separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
  step("pkg-config build of analytic_critic"
       COMMAND "${CXX}" -std=c++20 "${SOURCE_DIR}/examples/analytic_critic.cc" ${pc_flags} -o "${WORK_DIR}/pc_analytic_critic")
  step("run pkg-config analytic_critic" COMMAND "${WORK_DIR}/pc_analytic_critic")
endif()
message(STATUS "consumer test: every step passed")
