# The commit is read at every build, not only at configure time, so REPORT.md names the code that ran.
set(cipg_version_cc "${CMAKE_CURRENT_BINARY_DIR}/version.cc")
add_custom_target(cipg_git_commit
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${cipg_version_cc} -DVERSION=${PROJECT_VERSION}
          -P "${PROJECT_SOURCE_DIR}/cmake/CipgGitCommit.cmake"
  BYPRODUCTS "${cipg_version_cc}"
  COMMENT "Reading the git commit" VERBATIM)
add_library(cipg_core STATIC params.cc io.cc thread_pool.cc interrupt.cc output_folder.cc progress.cc "${cipg_version_cc}")
add_dependencies(cipg_core cipg_git_commit)
# Installed: what the public headers of every component use (docs/library.md). Not installed: the
# executable's plumbing, toml_text.h (TOML helpers, needs toml++), hash.h, io.h, output_folder.h,
# progress.h, thread_pool.h, version.h.
cipg_library(cipg_core core HEADERS error.h interrupt.h params.h rng.h)
# rng.h includes <pcg_random.hpp>: the installed package finds it again as cipg::pcg (cipgConfig.cmake)
target_link_libraries(cipg_core PUBLIC $<BUILD_INTERFACE:cipg_pcg> $<INSTALL_INTERFACE:cipg::pcg> Threads::Threads)
# The instruction set the libraries were compiled for, when CIPG_NATIVE picked one (Eigen's ABI
# depends on it: cmake/CipgCompileOptions.cmake); cipg's own targets have it from cipg_options.
if(CIPG_CONSUMER_ISA_FLAGS)
  target_compile_options(cipg_core INTERFACE $<INSTALL_INTERFACE:${CIPG_CONSUMER_ISA_FLAGS}>)
endif()
