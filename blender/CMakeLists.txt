# The Blender add-on (docs/blender.md): its installable zip and its tests.
#  - target `blender_addon` (`make blender-addon`): build/release/warpkit_blender.zip, the add-on
#    with the compiled warpkit module in its lib/ folder;
#  - test `blender.addon`: tests/blender/run_tests.py inside Blender, release builds only,
#    registered only where Blender is installed and the Python module is built here.
# Deferred to the end of the top-level directory, so it sees the Python module's target
# wherever python/ is added.
function(warpkit_blender_addon)
  find_program(WARPKIT_BLENDER blender)
  set(WARPKIT_PY_TARGET _warpkit)                       # the pybind11 module (python/)
  set(WARPKIT_PY_DIR ${PROJECT_BINARY_DIR}/python)      # where `make python` puts the package
  if(NOT TARGET ${WARPKIT_PY_TARGET})
    message(STATUS "Blender add-on: no Python module target ${WARPKIT_PY_TARGET}; no zip, no test")
    return()
  endif()

  # The zip is rebuilt when the add-on, the package's Python files or the module change (part of
  # the default build: it is small, and the tests install it).
  set(stage ${PROJECT_BINARY_DIR}/blender/stage)
  set(zip ${PROJECT_BINARY_DIR}/warpkit_blender.zip)
  file(GLOB addon_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/blender/warpkit_blender/*.py
    ${PROJECT_SOURCE_DIR}/python/warpkit/*.py ${PROJECT_SOURCE_DIR}/python/warpkit/*.pyi)
  add_custom_command(OUTPUT ${zip}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/blender/warpkit_blender
            ${stage}/warpkit_blender
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${WARPKIT_PY_DIR}/warpkit
            ${stage}/warpkit_blender/lib/warpkit
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}/warpkit_blender/__pycache__
            ${stage}/warpkit_blender/lib/warpkit/__pycache__
    COMMAND ${CMAKE_COMMAND} -E chdir ${stage}
            ${CMAKE_COMMAND} -E tar cf ${zip} --format=zip warpkit_blender
    DEPENDS ${addon_files} ${WARPKIT_PY_TARGET} $<TARGET_FILE:${WARPKIT_PY_TARGET}>
    COMMENT "Blender add-on: ${zip}"
    VERBATIM)
  add_custom_target(blender_addon ALL DEPENDS ${zip})
  if(TARGET warpkit_python_files)
    add_dependencies(blender_addon warpkit_python_files)
  endif()

  if(WARPKIT_BLENDER AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT WARPKIT_SANITIZE)
    add_test(NAME blender.addon
      COMMAND ${WARPKIT_BLENDER} -b --factory-startup --python-exit-code 1
              --python ${PROJECT_SOURCE_DIR}/tests/blender/run_tests.py)
    set_tests_properties(blender.addon PROPERTIES TIMEOUT 180
      ENVIRONMENT "PYTHONPATH=${WARPKIT_PY_DIR};WARPKIT_CLI=$<TARGET_FILE:warpkit_cli>;WARPKIT_BLENDER_ZIP=${zip}")
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL warpkit_blender_addon)
