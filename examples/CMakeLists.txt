# The examples as a project of their own, built against an installed cipg:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<cipg's install prefix>
#   cmake --build build-examples && ./build-examples/random_agent
# Copy this file with the example you start from; it uses find_package(cipg) only.
cmake_minimum_required(VERSION 3.25)
project(cipg_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The analytic core alone needs Eigen (and the header-only PCG), nothing else.
find_package(cipg 0.1 REQUIRED COMPONENTS envs algorithms)
add_executable(analytic_critic analytic_critic.cc)
target_link_libraries(analytic_critic PRIVATE cipg::algorithms)

option(CIPG_EXAMPLES_ANALYTIC_ONLY "Build only the examples that need the analytic core (no Bullet, Box2D, OSMesa)" OFF)
if(CIPG_EXAMPLES_ANALYTIC_ONLY)
  return()
endif()

# The physics engines and the renderer are components of their own, with their dependencies.
find_package(cipg 0.1 REQUIRED COMPONENTS envs_bullet envs_box2d algorithms render)
add_executable(random_agent random_agent.cc)
target_link_libraries(random_agent PRIVATE cipg::envs_bullet cipg::envs_box2d)
add_executable(cartpole_critic cartpole_critic.cc)
target_link_libraries(cartpole_critic PRIVATE cipg::envs_bullet cipg::algorithms)
add_executable(record_video record_video.cc)
target_link_libraries(record_video PRIVATE cipg::envs_bullet cipg::render)
