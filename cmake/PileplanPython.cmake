# Finds what the Python package needs and sets PILEPLAN_PYTHON_ENABLED.
#
# The interpreter: Debian's /usr/bin/python3 when there is one and -DPython_EXECUTABLE does not
# say otherwise, since numpy and pytest come from Debian's packages (python3-numpy,
# python3-pytest) and only that interpreter finds them; a python3 earlier on PATH (pyenv, a
# virtualenv) would build a module whose tests cannot import numpy. The module is built for that
# interpreter's ABI (cpython-311 on Debian 12), which any CPython 3.11 loads.
set(PILEPLAN_PYTHON_ENABLED OFF)
if(NOT PILEPLAN_PYTHON)
  return()
endif()
if(PILEPLAN_SANITIZE OR PILEPLAN_FUZZ)
  message(STATUS "pileplan: Python bindings off in sanitizer/fuzz builds")
  return()
endif()
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the interpreter the bindings are for")
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
if(NOT Python_FOUND)
  message(STATUS "pileplan: Python bindings off (no Python development files: python3-dev)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pileplan: Python bindings off (pybind11 not found: pybind11-dev)")
  return()
endif()
set(PILEPLAN_PYTHON_ENABLED ON)
message(STATUS "pileplan: Python bindings for ${Python_EXECUTABLE} (${Python_VERSION})")

# Where `cmake --install` puts the package: the interpreter's platlib relative to its prefix,
# so that the default prefix /usr/local gives /usr/local/lib/python3.11/dist-packages on Debian,
# which its python3 searches.
if(NOT DEFINED PILEPLAN_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -c
      "import os, sysconfig; s = sysconfig.get_default_scheme(); b = sysconfig.get_config_var('platbase'); b = os.path.join(b, 'local') if s == 'posix_local' else b; print(os.path.relpath(sysconfig.get_path('platlib', s), b))"
    OUTPUT_VARIABLE _pileplan_platlib OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0 OR _pileplan_platlib STREQUAL "")
    set(_pileplan_platlib "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages")
  endif()
  set(PILEPLAN_PYTHON_INSTALL_DIR "${_pileplan_platlib}" CACHE STRING
      "where the Python package is installed, relative to CMAKE_INSTALL_PREFIX")
endif()
