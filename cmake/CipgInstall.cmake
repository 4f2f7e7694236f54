# cmake --install <build> --prefix P: the libraries as the components of find_package(cipg), their
# public headers (include/cipg/<folder>/), cipgConfig.cmake + cipgConfigVersion.cmake, a pkg-config
# file for the analytic core (cipg.pc), the cipg and cipg_bench executables, the Python package and the docs.
# docs/library.md describes the layout and the components.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(CIPG_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/cipg")

# One export set per component, so that a component's targets file names only its own
# dependencies; cipgConfig.cmake finds those (find_dependency) before including it.
#   component    target              depends on (components)   external dependencies
set(cipg_component_targets_core cipg_core cipg_strict_fp)
set(cipg_component_targets_envs cipg_envs)
set(cipg_component_targets_envs_bullet cipg_envs_bullet)
set(cipg_component_targets_envs_box2d cipg_envs_box2d)
set(cipg_component_targets_algorithms cipg_algorithms)
set(cipg_component_targets_tasks cipg_tasks)
set(cipg_component_targets_experiments cipg_experiments)
set(cipg_component_targets_render cipg_render)
set(cipg_component_targets_cli cipg_cli cipg_paper cipg_sweep)  # the command line (paper, sweeps: internal)
set(cipg_component_targets_plugin cipg_plugin)                  # headers only: what a plug-in builds against
foreach(component core envs envs_bullet envs_box2d algorithms tasks experiments render cli plugin)
  install(TARGETS ${cipg_component_targets_${component}} EXPORT cipg-${component}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Development
          FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cipg COMPONENT Development)
  install(EXPORT cipg-${component} NAMESPACE cipg:: FILE cipg-${component}-targets.cmake
          DESTINATION ${CIPG_INSTALL_CMAKEDIR} COMPONENT Development)
endforeach()

# the components' umbrella headers <cipg/envs.h>, <cipg/algorithms.h>, ... (cipg_library)
get_property(cipg_umbrella_headers GLOBAL PROPERTY CIPG_UMBRELLA_HEADERS)
install(FILES ${cipg_umbrella_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cipg COMPONENT Development)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cipgConfig.cmake.in ${PROJECT_BINARY_DIR}/cipgConfig.cmake
                              INSTALL_DESTINATION ${CIPG_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cipgConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cipgConfig.cmake ${PROJECT_BINARY_DIR}/cipgConfigVersion.cmake
        DESTINATION ${CIPG_INSTALL_CMAKEDIR} COMPONENT Development)

# pkg-config: the analytic core (core, envs, algorithms): Eigen, and Highway (libcipg_envs.a's SIMD kernels).
# Relocatable: the prefix is found from the .pc file's own folder, so --prefix at install time works.
list(JOIN CIPG_CONSUMER_ISA_FLAGS " " CIPG_PC_ISA_FLAGS)
file(RELATIVE_PATH CIPG_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(${PROJECT_SOURCE_DIR}/cmake/cipg.pc.in ${PROJECT_BINARY_DIR}/cipg.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/cipg.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT Development)

install(TARGETS cipg RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
if(TARGET cipg_bench)
  install(TARGETS cipg_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
endif()
# The Python package: python/CMakeLists.txt (component Python).
install(FILES README.md BENCHMARKS.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT Documentation)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT Documentation)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT Documentation)
