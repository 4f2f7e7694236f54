# Every dependency comes from Debian's archive (scripts/setup.sh installs them); nothing downloads.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_path(PCG_INCLUDE_DIR pcg_random.hpp REQUIRED)
add_library(cipg_pcg INTERFACE)
target_include_directories(cipg_pcg SYSTEM INTERFACE ${PCG_INCLUDE_DIR})
# Physics engines, each linked only by the object library of the one backend that uses it (envs/).
# Bullet in double precision through pkg-config (Debian's BulletConfig.cmake is broken; the float64
# module adds -DBT_USE_DOUBLE_PRECISION and lists only the *-float64 libraries).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(box2d 2.4 CONFIG REQUIRED)  # box2d::box2d (2.4.1, float)
