# The Python package cipg (docs/python.md): the extension module cipg._core (pybind11) and the
# pure-Python package python/cipg/, assembled into <build>/python/cipg/ so that
#   PYTHONPATH=<build>/python python3 -c "import cipg"
# works from the build tree; cmake --install puts the same folder into site-packages
# (cmake/CipgInstall.cmake). The pytest suite (tests/python/) runs under CTest.
pybind11_add_module(cipg_python MODULE src/module.cc src/arrays.cc src/environments.cc src/vector_env.cc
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

if(CIPG_BUILD_TESTS)
  # One CTest entry per pytest file, so that ctest -j spreads them; PYTHONPATH is the build tree's
  # package and CIPG_EXE the executable the trajectory test compares with.
  file(GLOB CIPG_PYTEST_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(test_file ${CIPG_PYTEST_FILES})
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME Python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties(Python.${name} PROPERTIES LABELS python TIMEOUT 300
                         ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CIPG_EXE=$<TARGET_FILE:cipg>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
