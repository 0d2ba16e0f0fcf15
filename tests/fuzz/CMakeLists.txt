# libFuzzer targets, one per parser plus one whole deform. Configured by `make fuzz`
# (clang++, -DWARPKIT_FUZZ=ON); every source here is built with -fsanitize=fuzzer.
file(GLOB WARPKIT_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${WARPKIT_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE warpkit nlohmann_json::nlohmann_json)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
