# Part of the consumer test (tests/consumer/run.cmake): every installed public header, compiled in
# one translation unit against the installed package only. A public header that includes a header
# that is not installed, or needs an include path the exported targets do not give, fails here.
cmake_minimum_required(VERSION 3.25)
project(cipg_consumer_headers LANGUAGES CXX)
# No CMAKE_CXX_STANDARD here: the exported targets carry cxx_std_20 (a header needing C++20 fails
# here if they do not; GCC 12 defaults to C++17).
find_package(cipg REQUIRED)
get_filename_component(include_root "${cipg_DIR}/../../../include" ABSOLUTE)
file(GLOB_RECURSE headers RELATIVE "${include_root}" "${include_root}/cipg/*.h")
list(SORT headers)
list(LENGTH headers count)
if(count EQUAL 0)
  message(FATAL_ERROR "no header installed under ${include_root}/cipg")
endif()
set(text "// generated: every installed header of cipg\n")
foreach(h IN LISTS headers)
  string(APPEND text "#include <${h}>\n")
endforeach()
string(APPEND text "int main() { return 0; }\n")
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/all_headers.cc" "${text}")
add_executable(all_headers "${CMAKE_CURRENT_BINARY_DIR}/all_headers.cc")
target_link_libraries(all_headers PRIVATE cipg::core cipg::envs cipg::envs_bullet cipg::envs_box2d cipg::algorithms
                                          cipg::tasks cipg::experiments cipg::render)
message(STATUS "all_headers.cc includes ${count} installed headers")
