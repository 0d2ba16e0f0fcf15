# libFuzzer targets, one per parser plus one whole deform (clang++, -DWARPKIT_FUZZ=ON); every
# source here is built with -fsanitize=fuzzer. Two builds use them: `make fuzz` (scripts/fuzz.sh,
# coverage-instrumented library, time-boxed fuzzing) and the asan preset, where ctest replays
# each seed corpus once (fuzz.<target>, deterministic: -runs=0 runs every seed and stops).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WARPKIT_FUZZ needs clang++ (libFuzzer); this is ${CMAKE_CXX_COMPILER_ID}")
endif()
file(GLOB WARPKIT_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${WARPKIT_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE warpkit nlohmann_json::nlohmann_json)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  string(REGEX REPLACE "^fuzz_" "" corpus ${name})
  if(WARPKIT_TESTS)
    add_test(NAME fuzz.${corpus}
      COMMAND ${name} -runs=0 -timeout=10 -rss_limit_mb=2048 -max_len=65536
              ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  endif()
endforeach()
