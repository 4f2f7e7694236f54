# The command line: the `cipg` subcommands as a library (cipg_cli, cipg::cli, entry point
# cli/cli.h; the option structs and plumbing in commands.h stay internal), the `cipg` executable,
# a thin main over it, and what plug-ins are built against (cipg::plugin, cli/plugin.h).
add_library(cipg_cli STATIC app.cc plugins.cc cmd_envs.cc cmd_algorithms.cc cmd_compare.cc cmd_rollout.cc cmd_run.cc
                            cmd_figure.cc cmd_reproduce.cc cmd_sweep.cc cmd_render.cc)
add_library(cipg::cli ALIAS cipg_cli)
set_target_properties(cipg_cli PROPERTIES EXPORT_NAME cli)
target_link_libraries(cipg_cli PRIVATE cipg_paper cipg_sweep cipg_render cipg_envs_bullet cipg_envs_box2d
                                       $<BUILD_INTERFACE:cipg_options> $<BUILD_INTERFACE:CLI11::CLI11> ${CMAKE_DL_LIBS})
target_include_directories(cipg_cli PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_include_directories(cipg_cli INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/cipg>)

# cli/plugin_abi.h: the version and a digest of the public headers a plug-in compiles against,
# read at every build (rewritten only when it changes).
set(cipg_plugin_abi_h "${PROJECT_BINARY_DIR}/generated/cli/plugin_abi.h")
add_custom_target(cipg_plugin_abi
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${cipg_plugin_abi_h} -DVERSION=${PROJECT_VERSION}
          -P "${PROJECT_SOURCE_DIR}/cmake/CipgPluginAbi.cmake"
  BYPRODUCTS "${cipg_plugin_abi_h}"
  COMMENT "Digesting the headers plug-ins are built against" VERBATIM)
add_dependencies(cipg_cli cipg_plugin_abi)

# What a plug-in links: cipg's headers and their usage requirements, no library. Its references
# to cipg resolve against the executable at dlopen (docs/extending.md, "Plug-ins").
add_library(cipg_plugin INTERFACE)
add_library(cipg::plugin ALIAS cipg_plugin)
set_target_properties(cipg_plugin PROPERTIES EXPORT_NAME plugin)
target_include_directories(cipg_plugin INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                 $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/cipg>)
target_link_libraries(cipg_plugin INTERFACE Eigen3::Eigen $<BUILD_INTERFACE:cipg_pcg> $<INSTALL_INTERFACE:cipg::pcg>)
target_compile_features(cipg_plugin INTERFACE cxx_std_20)
if(CIPG_CONSUMER_ISA_FLAGS)  # Eigen's alignment must match the executable's (cli/plugin.h checks it)
  target_compile_options(cipg_plugin INTERFACE ${CIPG_CONSUMER_ISA_FLAGS})
endif()
add_dependencies(cipg_plugin cipg_plugin_abi)
# installed: the entry points cli/cli.h (cipg::cli::main) and cli/plugin.h with its generated header
target_sources(cipg_plugin INTERFACE FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES cli.h plugin.h)
install(FILES ${cipg_plugin_abi_h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cipg/cli COMPONENT Development)

# The executable exports its symbols (ENABLE_EXPORTS: -rdynamic) and holds every object of the
# libraries a plug-in builds on (--whole-archive), so a plug-in's references to cipg resolve
# against it; measured: docs/extending.md ("What loading costs").
add_executable(cipg main.cc)
set_target_properties(cipg PROPERTIES ENABLE_EXPORTS ON)
set(cipg_plugin_facing cipg_core cipg_envs cipg_algorithms cipg_tasks cipg_experiments)
set(cipg_whole_archive "LINKER:--whole-archive")
foreach(lib IN LISTS cipg_plugin_facing)
  list(APPEND cipg_whole_archive "$<TARGET_FILE:${lib}>")
endforeach()
list(APPEND cipg_whole_archive "LINKER:--no-whole-archive")
target_link_options(cipg PRIVATE ${cipg_whole_archive})
target_link_libraries(cipg PRIVATE cipg_cli ${cipg_plugin_facing} cipg_options)
