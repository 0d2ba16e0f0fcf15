find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE WARPKIT_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/curves/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/surfaces/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/warps/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/implicit/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
if(WARPKIT_RENDER)
  file(GLOB_RECURSE WARPKIT_RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp)
  list(APPEND WARPKIT_TEST_SOURCES ${WARPKIT_RENDER_TEST_SOURCES})
endif()
add_executable(warpkit_tests test_main.cpp ${WARPKIT_TEST_SOURCES})
target_include_directories(warpkit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(warpkit_tests PRIVATE warpkit GTest::gtest nlohmann_json::nlohmann_json
  TinyGLTF::TinyGLTF)  # tinygltf builds the glTF test files (tests/io/gltf_io_test.cpp)
if(WARPKIT_RENDER)
  target_link_libraries(warpkit_tests PRIVATE warpkit_render)
  target_compile_definitions(warpkit_tests PRIVATE WARPKIT_HAS_RENDER=1)
endif()
target_compile_definitions(warpkit_tests PRIVATE
  WARPKIT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WARPKIT_CLI="$<TARGET_FILE:warpkit_cli>")
add_dependencies(warpkit_tests warpkit_cli)
# NO_PRETTY_VALUES: parameterised cases are named by index (their values are raw bytes)
gtest_discover_tests(warpkit_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)

# find_package(warpkit) from an installed tree works (issue 2: exported package config).
# Not in sanitizer builds: the consumer is built without the sanitizer runtime.
if(NOT WARPKIT_SANITIZE)
  add_test(NAME package.find_package_after_install
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package-check -P ${CMAKE_CURRENT_SOURCE_DIR}/package/check_install.cmake)
endif()

# Blender 3.4's Lattice modifier as the lattice deformer's reference (tests/blender,
# docs/lattice.md): release builds only (it times nothing but starts Blender, ~2 s), and reported
# as skipped (exit 77) where Blender is not installed.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT WARPKIT_SANITIZE)
  find_program(WARPKIT_BLENDER blender)
  if(WARPKIT_BLENDER)
    add_test(NAME blender.lattice_modifier
      COMMAND ${WARPKIT_BLENDER} -b --factory-startup --python-exit-code 1
              --python ${CMAKE_CURRENT_SOURCE_DIR}/blender/lattice_reference.py
              -- $<TARGET_FILE:warpkit_cli> ${CMAKE_CURRENT_BINARY_DIR}/blender-lattice)
  else()
    add_test(NAME blender.lattice_modifier COMMAND sh -c "echo 'blender not found: skipped'; exit 77")
  endif()
  set_tests_properties(blender.lattice_modifier PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# glTF files the tests write pass the Khronos validator (npm gltf-validator, tests/gltf/): the
# glTF tests run again writing into one folder, then validate.js checks every file there.
find_program(WARPKIT_NODE node)
find_program(WARPKIT_NPM npm)
if(WARPKIT_NODE AND WARPKIT_NPM AND NOT WARPKIT_SANITIZE)
  add_test(NAME gltf.validator
    COMMAND ${CMAKE_COMMAND} -DTESTS=$<TARGET_FILE:warpkit_tests> -DNODE=${WARPKIT_NODE}
            -DNPM=${WARPKIT_NPM} -DPACKAGE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/gltf
            -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/gltf-out -P ${CMAKE_CURRENT_SOURCE_DIR}/gltf/validate.cmake)
endif()
