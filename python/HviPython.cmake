# What the hvi Python module needs, found once for the top-level CMakeLists.txt:
# Debian's /usr/bin/python3 (its NumPy, pytest and matplotlib come from apt; an
# interpreter earlier on PATH, e.g. a pyenv one, usually has none of them) unless
# -DPython3_EXECUTABLE=... says otherwise, its headers, NumPy and pybind11.
# Sets hvi_python_found and hvi_python_missing (why not).
include_guard(GLOBAL)
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the hvi module")
endif()
set(hvi_python_found OFF)
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python3_FOUND)
  set(hvi_python_missing "no Python 3 interpreter with its headers (python3-dev)")
else()
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE hvi_numpy_rc
                  OUTPUT_QUIET ERROR_QUIET)
  # pybind11 finds Python through the Python3 found above (FindPython mode).
  find_package(pybind11 2.6 CONFIG QUIET)
  if(NOT hvi_numpy_rc EQUAL 0)
    set(hvi_python_missing "no NumPy for ${Python3_EXECUTABLE} (python3-numpy)")
  elseif(NOT pybind11_FOUND)
    set(hvi_python_missing "no pybind11 (pybind11-dev)")
  else()
    set(hvi_python_found ON)
  endif()
endif()
if(NOT hvi_python_found)
  message(STATUS "hvi Python module off: ${hvi_python_missing}")
endif()
