# Every dependency comes from Debian's archive (scripts/setup.sh installs them); nothing downloads.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(Threads REQUIRED)
# Google Highway (libhwy-dev): SIMD with runtime dispatch and vectorised sin/cos/exp for the batched
# analytic environments, features and policy (envs/batch_analytic.cc, algorithms/batch_kernels.cc).
find_package(hwy 1.0 CONFIG REQUIRED)
find_path(PCG_INCLUDE_DIR pcg_random.hpp REQUIRED)
add_library(cipg_pcg INTERFACE)
target_include_directories(cipg_pcg SYSTEM INTERFACE ${PCG_INCLUDE_DIR})
# Physics engines, each linked only by the object library of the one backend that uses it (envs/).
# Bullet in double precision through pkg-config (Debian's BulletConfig.cmake is broken; the float64
# module adds -DBT_USE_DOUBLE_PRECISION and lists only the *-float64 libraries).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(box2d 2.4 CONFIG REQUIRED)  # box2d::box2d (2.4.1, float)

# MPI (Open MPI from Debian) for `mpirun cipg sweep`; optional. FindMPI's C component needs the C
# language, enabled only for this. The option defaults to ON when MPI is found.
if(NOT DEFINED CIPG_WITH_MPI OR CIPG_WITH_MPI)
  enable_language(C)
  find_package(MPI COMPONENTS C)
endif()
option(CIPG_WITH_MPI "Build the MPI driver of `cipg sweep` (needs an MPI library, e.g. libopenmpi-dev)" ${MPI_C_FOUND})
if(CIPG_WITH_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "CIPG_WITH_MPI is ON but no MPI C library was found; install libopenmpi-dev or pass -DCIPG_WITH_MPI=OFF")
endif()
