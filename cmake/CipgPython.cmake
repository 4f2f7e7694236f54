# Python 3 (interpreter and extension-module headers), NumPy and pybind11 for the Python package
# (python/). Sets CIPG_PYTHON_FOUND, the default of CIPG_BUILD_PYTHON. Debian's packages suffice:
# python3-dev, python3-numpy, pybind11-dev. Pass -DPython3_EXECUTABLE=... to choose an interpreter;
# otherwise the python3 on PATH is used if it imports NumPy, else /usr/bin/python3 (a user-level
# interpreter such as pyenv's usually lacks Debian's NumPy and pybind11).
set(CIPG_PYTHON_FOUND OFF)
if(DEFINED CIPG_BUILD_PYTHON AND NOT CIPG_BUILD_PYTHON)
  return()
endif()
if(CIPG_SANITIZE OR CIPG_FUZZ)
  # an instrumented extension module needs the sanitizer runtime preloaded into python3
  message(STATUS "Python bindings off by default in sanitizer and fuzz builds")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE)
  find_program(CIPG_PATH_PYTHON3 python3)
  foreach(candidate ${CIPG_PATH_PYTHON3} /usr/bin/python3)
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE numpy_status OUTPUT_QUIET ERROR_QUIET)
      if(numpy_status EQUAL 0)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "Python 3 interpreter of the Python package")
        break()
      endif()
    endif()
  endforeach()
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
else()
  message(STATUS "Python bindings: ${Python3_EXECUTABLE} (${Python3_VERSION}), NumPy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION}")
endif()
