# Python 3 (interpreter and extension-module headers), NumPy and pybind11 for the Python package
# (python/, docs/python.md). Sets CIPG_PYTHON_FOUND, the default of CIPG_BUILD_PYTHON. Debian's
# packages suffice: python3-dev, python3-numpy, pybind11-dev.
#
# The interpreter: -DPython3_EXECUTABLE=... if given (pip install . passes the interpreter running
# pip). Otherwise the python3 on PATH, because that is what a user types; if it cannot import NumPy
# (a pyenv or other user-level interpreter usually cannot see Debian's python3-numpy), the module is
# built for /usr/bin/python3 instead and configure says so with a warning, naming both, because then
# `python3 -c "import cipg"` will not work and `/usr/bin/python3` must be used. The chosen
# interpreter is printed ("Python bindings: ...") and recorded in the package (cipg.BUILD_INFO).
set(CIPG_PYTHON_FOUND OFF)
if(DEFINED CIPG_BUILD_PYTHON AND NOT CIPG_BUILD_PYTHON)
  return()
endif()
if(CIPG_SANITIZE OR CIPG_FUZZ)
  # an instrumented extension module needs the sanitizer runtime preloaded into python3
  message(STATUS "Python bindings off by default in sanitizer and fuzz builds")
  return()
endif()
find_program(CIPG_PATH_PYTHON3 python3 NO_CACHE)
set(cipg_path_python_has_numpy OFF)
if(CIPG_PATH_PYTHON3)
  execute_process(COMMAND "${CIPG_PATH_PYTHON3}" -c "import numpy" RESULT_VARIABLE numpy_status OUTPUT_QUIET ERROR_QUIET)
  if(numpy_status EQUAL 0)
    set(cipg_path_python_has_numpy ON)
  endif()
endif()
if(NOT DEFINED Python3_EXECUTABLE)
  if(cipg_path_python_has_numpy)
    set(Python3_EXECUTABLE "${CIPG_PATH_PYTHON3}" CACHE FILEPATH "Python 3 interpreter of the Python package")
  elseif(EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter of the Python package")
  endif()
endif()
# Say so, at every configure, when `python3` typed by a user is not the interpreter built for.
if(CIPG_PATH_PYTHON3 AND DEFINED Python3_EXECUTABLE)
  file(REAL_PATH "${CIPG_PATH_PYTHON3}" cipg_path_real)
  file(REAL_PATH "${Python3_EXECUTABLE}" cipg_chosen_real)
  if(NOT cipg_path_real STREQUAL cipg_chosen_real)
    if(cipg_path_python_has_numpy)
      set(cipg_level STATUS)
      set(cipg_reason "")
    else()
      set(cipg_level WARNING)
      set(cipg_reason " (it cannot import NumPy)")
    endif()
    message(${cipg_level} "The Python package cipg is built for ${Python3_EXECUTABLE}, not for the python3 on PATH "
                          "(${CIPG_PATH_PYTHON3}${cipg_reason}): run it with that interpreter "
                          "(PYTHONPATH=${PROJECT_BINARY_DIR}/python ${Python3_EXECUTABLE}), or configure with "
                          "-DPython3_EXECUTABLE=<interpreter> for one that has NumPy and its headers (docs/python.md).")
  endif()
endif()
find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module NumPy)
if(Python3_Interpreter_FOUND AND Python3_Development.Module_FOUND AND Python3_NumPy_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(CIPG_PYTHON_FOUND ON)
  endif()
endif()
if(NOT CIPG_PYTHON_FOUND)
  message(STATUS "Python bindings off: need python3-dev, python3-numpy and pybind11-dev (found: "
                 "interpreter ${Python3_EXECUTABLE}, NumPy ${Python3_NumPy_FOUND}, pybind11 ${pybind11_FOUND})")
  return()
endif()
message(STATUS "Python bindings: ${Python3_EXECUTABLE} (${Python3_VERSION}), NumPy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION}")

# Where cmake --install puts the package, relative to the prefix: empty = derived from the
# interpreter (cmake/python_site_dir.py: its own site-packages folder under the prefix, e.g.
# lib/python3.11/dist-packages for Debian's python3 and /usr/local).
get_property(cipg_old_help CACHE CIPG_PYTHON_INSTALL_DIR PROPERTY HELPSTRING)
if(cipg_old_help STREQUAL "Where cmake --install puts the Python package cipg, relative to the prefix")
  unset(CIPG_PYTHON_INSTALL_DIR CACHE)  # the fixed lib/pythonX.Y/site-packages default of older trees
endif()
set(CIPG_PYTHON_INSTALL_DIR "" CACHE STRING
    "Where cmake --install puts the Python package cipg, relative to the prefix (empty: derived from the interpreter)")
if(CIPG_PYTHON_INSTALL_DIR)
  set(CIPG_PYTHON_SITE_DIR "${CIPG_PYTHON_INSTALL_DIR}")
  set(cipg_site_status "as given by CIPG_PYTHON_INSTALL_DIR")
else()
  execute_process(COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_LIST_DIR}/python_site_dir.py" "${CMAKE_INSTALL_PREFIX}"
                  OUTPUT_VARIABLE cipg_site_output RESULT_VARIABLE cipg_site_status OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT cipg_site_status EQUAL 0)
    message(FATAL_ERROR "cmake/python_site_dir.py failed under ${Python3_EXECUTABLE} (status ${cipg_site_status})")
  endif()
  string(REPLACE "\n" ";" cipg_site_output "${cipg_site_output}")
  list(GET cipg_site_output 0 CIPG_PYTHON_SITE_DIR)
  list(GET cipg_site_output 1 cipg_site_on_path)
  if(cipg_site_on_path STREQUAL "on_path")
    set(cipg_site_status "on the sys.path of ${Python3_EXECUTABLE}")
  else()
    set(cipg_site_status "not on the sys.path of ${Python3_EXECUTABLE}: set PYTHONPATH")
  endif()
endif()
message(STATUS "Python package: cmake --install puts it into ${CMAKE_INSTALL_PREFIX}/${CIPG_PYTHON_SITE_DIR} (${cipg_site_status})")
