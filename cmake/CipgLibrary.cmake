# cipg_library(<target> <component> HEADERS <public headers...>)
# Makes <target> (a static library of cipg) installable as cipg::<component>: its alias, its export
# name, its public headers as a header file set (installed beside each other under
# include/cipg/<folder>/, docs/library.md), and cipg's warning and floating-point flags PRIVATE.
include(GNUInstallDirs)
function(cipg_library target component)
  cmake_parse_arguments(ARG "" "" "HEADERS" ${ARGN})
  add_library(cipg::${component} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${component})
  # BASE_DIRS is the repository root: "core/params.h" resolves in the build tree and installs as
  # include/cipg/core/params.h; the set's install destination (include/cipg) becomes an include
  # directory of the exported target, and include/ is added for <cipg/core/params.h>.
  target_sources(${target} PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES ${ARG_HEADERS})
  target_include_directories(${target} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:cipg_options>)
endfunction()
