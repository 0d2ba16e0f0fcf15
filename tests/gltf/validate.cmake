# ctest `gltf.validator`: runs the glTF tests with WARPKIT_GLTF_OUT=OUT_DIR (every file they
# write lands there), then the Khronos glTF validator on each (0 errors required).
# Installs the validator with `npm ci` (package-lock.json) the first time.
if(NOT EXISTS ${PACKAGE_DIR}/node_modules/gltf-validator)
  execute_process(COMMAND ${NPM} ci --no-audit --no-fund WORKING_DIRECTORY ${PACKAGE_DIR}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "npm ci in ${PACKAGE_DIR} failed")
  endif()
endif()
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} -E env WARPKIT_GLTF_OUT=${OUT_DIR}
                ${TESTS} --gtest_filter=GltfIoTest.*:CliAnimateGltfTest.* RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the glTF tests failed")
endif()
file(GLOB files ${OUT_DIR}/*.glb ${OUT_DIR}/*.gltf)
# Files that must be refused (bad_*) are inputs of the error tests, not outputs.
list(FILTER files EXCLUDE REGEX "/bad_[^/]*$")
list(LENGTH files count)
if(count LESS 8)
  message(FATAL_ERROR "expected the glTF tests to write at least 8 files, found ${count}")
endif()
execute_process(COMMAND ${NODE} ${PACKAGE_DIR}/validate.js ${files} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the glTF validator found errors")
endif()
