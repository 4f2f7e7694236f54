# The commit is read at every build, not only at configure time, so REPORT.md names the code that ran.
set(cipg_version_cc "${CMAKE_CURRENT_BINARY_DIR}/version.cc")
add_custom_target(cipg_git_commit
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${cipg_version_cc} -DVERSION=${PROJECT_VERSION}
          -P "${PROJECT_SOURCE_DIR}/cmake/CipgGitCommit.cmake"
  BYPRODUCTS "${cipg_version_cc}"
  COMMENT "Reading the git commit" VERBATIM)
add_library(cipg_core STATIC params.cc io.cc thread_pool.cc interrupt.cc output_folder.cc "${cipg_version_cc}")
add_dependencies(cipg_core cipg_git_commit)
target_link_libraries(cipg_core PUBLIC cipg_options cipg_pcg Threads::Threads)
