# The Python package cipg (docs/python.md): the extension module cipg._core (pybind11) and the
# pure-Python package python/cipg/, assembled into <build>/python/cipg/ so that
#   PYTHONPATH=<build>/python python3 -c "import cipg"
# works from the build tree; cmake --install puts the same folder into site-packages
# (cmake/CipgInstall.cmake). The pytest suite (tests/python/) is registered in tests/CMakeLists.txt.
pybind11_add_module(cipg_python MODULE src/module.cc src/arrays.cc src/environments.cc
                                       src/bind_vector.cc src/bind_critics.cc src/bind_features.cc)
set(CIPG_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/cipg)
set_target_properties(cipg_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${CIPG_PYTHON_PACKAGE_DIR})
target_link_libraries(cipg_python PRIVATE cipg_tasks cipg_envs_bullet cipg_envs_box2d cipg_render cipg_options)

# The pure-Python files, copied at configure time (CMake re-runs when one changes).
file(GLOB CIPG_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cipg/*.py)
foreach(source ${CIPG_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${CIPG_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()
