find_package(benchmark REQUIRED)
file(GLOB WARPKIT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${WARPKIT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(warpkit_${name} ${src})
  target_link_libraries(warpkit_${name} PRIVATE warpkit benchmark::benchmark)
  target_include_directories(warpkit_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)  # core/memory_advice.h
  if(WARPKIT_HAVE_SIMD)  # warps_bench's sincos floor calls warps/sleef_wide.h
    target_compile_definitions(warpkit_${name} PRIVATE WARPKIT_HAVE_SIMD=1)
  endif()
endforeach()
