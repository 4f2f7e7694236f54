# The Python package cipg (docs/python.md): the extension module cipg._core (pybind11) and the
# pure-Python package python/cipg/ (with its type stubs), assembled into <build>/python/cipg/ so that
#   PYTHONPATH=<build>/python <interpreter> -c "import cipg"
# works from the build tree; cmake --install (component Python) puts the same files and a
# cipg-<version>.dist-info into the interpreter's site folder (cmake/CipgPython.cmake), and
# pip install . (setup.py) builds the target and installs that component into a wheel. The pytest
# suite (tests/python/) is registered in tests/CMakeLists.txt.
pybind11_add_module(cipg_python MODULE src/module.cc src/arrays.cc src/environments.cc
                                       src/bind_vector.cc src/bind_critics.cc src/bind_features.cc src/bind_tasks.cc
                                       src/bind_benchmark.cc)
set(CIPG_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/cipg)
set_target_properties(cipg_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${CIPG_PYTHON_PACKAGE_DIR})
target_link_libraries(cipg_python PRIVATE cipg_experiments cipg_envs_bullet cipg_envs_box2d cipg_render cipg_options)

# The pure-Python files, the stubs and the py.typed marker, copied at configure time (CMake re-runs
# when one changes), and _build_info.py: the interpreter this module was built for.
file(GLOB CIPG_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cipg/*.py ${CMAKE_CURRENT_SOURCE_DIR}/cipg/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/cipg/py.typed)
list(FILTER CIPG_PYTHON_SOURCES EXCLUDE REGEX "_build_info\\.py$")
foreach(source ${CIPG_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${CIPG_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/build_info.py.in ${CIPG_PYTHON_PACKAGE_DIR}/_build_info.py @ONLY)

# cmake --install: the package and its metadata (importlib.metadata.version("cipg"), pip show cipg).
set(CIPG_DIST_INFO cipg-${PROJECT_VERSION}.dist-info)
install(TARGETS cipg_python LIBRARY DESTINATION ${CIPG_PYTHON_SITE_DIR}/cipg COMPONENT Python)
install(FILES ${CIPG_PYTHON_SOURCES} ${CIPG_PYTHON_PACKAGE_DIR}/_build_info.py DESTINATION ${CIPG_PYTHON_SITE_DIR}/cipg
        COMPONENT Python)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/METADATA.in ${PROJECT_BINARY_DIR}/python/${CIPG_DIST_INFO}/METADATA @ONLY)
file(WRITE ${PROJECT_BINARY_DIR}/python/${CIPG_DIST_INFO}/INSTALLER "cmake\n")
# RECORD: every installed file, so that pip uninstall cipg can remove a cmake --install.
set(cipg_record "")
foreach(source ${CIPG_PYTHON_SOURCES} _build_info.py)
  get_filename_component(name ${source} NAME)
  string(APPEND cipg_record "cipg/${name},,\n")
endforeach()
string(APPEND cipg_record "cipg/$<TARGET_FILE_NAME:cipg_python>,,\n")
foreach(name METADATA INSTALLER RECORD)
  string(APPEND cipg_record "${CIPG_DIST_INFO}/${name},,\n")
endforeach()
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/python/${CIPG_DIST_INFO}/RECORD CONTENT "${cipg_record}")
install(DIRECTORY ${PROJECT_BINARY_DIR}/python/${CIPG_DIST_INFO} DESTINATION ${CIPG_PYTHON_SITE_DIR} COMPONENT Python)
