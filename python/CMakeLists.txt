# The Python package `warpkit` (docs/python.md): the pybind11 module _warpkit, built next to a copy
# of the pure-Python part in ${PROJECT_BINARY_DIR}/python/warpkit, so that
#   PYTHONPATH=build/release/python /usr/bin/python3 -c 'import warpkit'
# works. Built against Debian's /usr/bin/python3 (where pybind11-dev and python3-numpy are), never
# a python3 that comes first in PATH (pyenv): the compiled module only loads into the interpreter
# it was built for.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the warpkit module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
  message(STATUS "warpkit: Python module off (needs pybind11-dev, python3-dev, python3-numpy)")
  return()
endif()

file(GLOB WARPKIT_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation (minutes of CI link time for no measurable gain: the
# hot loops are in the library, compiled without LTO).
pybind11_add_module(_warpkit NO_EXTRAS ${WARPKIT_PYTHON_SOURCES})
target_link_libraries(_warpkit PRIVATE warpkit)
if(TARGET warpkit_render)
  # A static library linked into a shared module must be position-independent (warpkit is).
  set_target_properties(warpkit_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(_warpkit PRIVATE warpkit_render)
  target_compile_definitions(_warpkit PRIVATE WARPKIT_PYTHON_RENDER=1)
endif()
target_compile_options(_warpkit PRIVATE -Wall -Wextra)
set(WARPKIT_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/warpkit)
set_target_properties(_warpkit PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${WARPKIT_PYTHON_DIR})

# The pure-Python part, copied beside the module whenever it changes.
file(GLOB WARPKIT_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/warpkit/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/warpkit/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/warpkit/py.typed)
set(WARPKIT_PYTHON_COPIES)
foreach(f ${WARPKIT_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${WARPKIT_PYTHON_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${WARPKIT_PYTHON_DIR}/${name}
    DEPENDS ${f} VERBATIM)
  list(APPEND WARPKIT_PYTHON_COPIES ${WARPKIT_PYTHON_DIR}/${name})
endforeach()
add_custom_target(warpkit_python_files ALL DEPENDS ${WARPKIT_PYTHON_COPIES})
# `make python`: the module, its package and the CLI the tests compare with.
add_custom_target(warpkit_python DEPENDS _warpkit warpkit_python_files warpkit_cli)

# pytest (tests/python) in one ctest: one interpreter, so the CLI runs it compares with are
# made once for all test files (tests/python/conftest.py, cli_deforms).
if(WARPKIT_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
    RESULT_VARIABLE WARPKIT_NO_PYTEST OUTPUT_QUIET ERROR_QUIET)
  if(WARPKIT_NO_PYTEST)
    message(STATUS "warpkit: Python tests off (needs python3-pytest)")
  else()
    add_test(NAME python.pytest
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider tests/python
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.pytest PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;WARPKIT_CLI=$<TARGET_FILE:warpkit_cli>;PYTEST_DISABLE_PLUGIN_AUTOLOAD=1;PYTHONDONTWRITEBYTECODE=1")
  endif()
endif()
