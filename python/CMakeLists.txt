# The Python module pmbc (docs/python.md): the package python/pmbc/ around the compiled
# extension _pmbc (pybind11), for Debian's interpreter /usr/bin/python3 and its numpy.
# In the build tree: PYTHONPATH=build/python. Installed by `cmake --install` into
# PMBC_PYTHON_INSTALL_DIR under the prefix.
#
# PMBC_PYTHON (top CMakeLists.txt): AUTO builds it when pybind11, the interpreter's headers
# and numpy are found; ON requires them; OFF, or PMBC_SANITIZE, leaves it out.

# pybind11 2.10's classic mode (FindPythonLibsNew) reads PYTHON_EXECUTABLE: Debian's
# interpreter by default, not whichever python3 comes first on PATH.
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the pmbc module is built for")
endif()

set(pmbc_python_missing "")
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT pybind11_FOUND)
  set(pmbc_python_missing "pybind11 (pybind11-dev)")
else()
  execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import numpy"
                  RESULT_VARIABLE pmbc_numpy_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT pmbc_numpy_rc EQUAL 0)
    set(pmbc_python_missing "numpy for ${PYTHON_EXECUTABLE} (python3-numpy)")
  endif()
endif()
if(pmbc_python_missing)
  if(PMBC_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "PMBC_PYTHON=ON but ${pmbc_python_missing} is missing: bash scripts/install-deps.sh")
  endif()
  message(STATUS "pmbc: Python module off: ${pmbc_python_missing} not found (bash scripts/install-deps.sh)")
  return()
endif()
message(STATUS "pmbc: Python module on, for ${PYTHON_EXECUTABLE}")

set(pmbc_python_dir ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(pmbc_python MODULE NO_EXTRAS
  src/chemistry.cpp
  src/errors.cpp
  src/estimation.cpp
  src/module.cpp
  src/run.cpp
  src/study.cpp
)
set_target_properties(pmbc_python PROPERTIES
  OUTPUT_NAME _pmbc
  LIBRARY_OUTPUT_DIRECTORY ${pmbc_python_dir}/pmbc)
target_include_directories(pmbc_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pmbc_python PRIVATE pmbc_batch)
# NO_EXTRAS: no LTO and no strip, so the libraries' code is what the command line runs.

# The pure-Python part, copied next to the extension (a change reconfigures).
set(pmbc_python_files __init__.py __init__.pyi py.typed)
foreach(f IN LISTS pmbc_python_files)
  configure_file(pmbc/${f} ${pmbc_python_dir}/pmbc/${f} COPYONLY)
endforeach()

# Installed into the prefix's Python path: lib/python3.X/dist-packages is on Debian's
# sys.path for the prefixes /usr and /usr/local; for another prefix, PYTHONPATH.
execute_process(
  COMMAND ${PYTHON_EXECUTABLE} -c "import sys; print(f'lib/python{sys.version_info[0]}.{sys.version_info[1]}/dist-packages')"
  OUTPUT_VARIABLE pmbc_python_default_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
set(PMBC_PYTHON_INSTALL_DIR ${pmbc_python_default_dir} CACHE STRING
    "Where `cmake --install` puts the package pmbc, relative to the prefix")
install(TARGETS pmbc_python LIBRARY DESTINATION ${PMBC_PYTHON_INSTALL_DIR}/pmbc COMPONENT python)
list(TRANSFORM pmbc_python_files PREPEND pmbc/)
install(FILES ${pmbc_python_files} DESTINATION ${PMBC_PYTHON_INSTALL_DIR}/pmbc COMPONENT python)
