# A cipg plug-in built against the installed package:
#   cmake -S examples/plugin -B build-plugin -DCMAKE_PREFIX_PATH=<cipg's install prefix>
#   cmake --build build-plugin
#   cipg --plugin build-plugin/libcipg_example_plugin.so run --env puck --algorithm random-search
cmake_minimum_required(VERSION 3.25)
project(cipg_example_plugin LANGUAGES CXX)
find_package(cipg 0.1 REQUIRED COMPONENTS plugin)
add_library(cipg_example_plugin MODULE plugin.cc)
target_link_libraries(cipg_example_plugin PRIVATE cipg::plugin)  # cipg's headers; its symbols come from `cipg`
