cmake_minimum_required(VERSION 3.21)
project(warpkit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(WARPKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WARPKIT_RENDER "Build the OSMesa renderer (warpkit_render) and `warpkit render`" ON)
option(WARPKIT_TESTS "Build the tests" ON)
option(WARPKIT_BENCH "Build the benchmarks" ON)
option(WARPKIT_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# The WebAssembly build of the editor (web/, docs/editor.md) needs the library only.
option(WARPKIT_CLI "Build the command-line tool (apps/warpkit) and the examples" ON)
# The Python package (python/, docs/python.md); skipped when pybind11, Python 3 dev or numpy is
# missing. Off in sanitizer builds: an ASan extension cannot load into a normal python.
option(WARPKIT_PYTHON "Build the Python module warpkit._warpkit (pybind11, numpy)" ON)

if(WARPKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# Number text (src/core/number_text.cpp): {fmt} formats, fast_float parses; both header-only and
# both build where libc++ has no floating-point to_chars/from_chars (Emscripten 3.1.6).
find_package(fmt REQUIRED)
find_package(FastFloat REQUIRED)
find_package(OpenMP)
# glTF 2.0 reading and writing (src/io/gltf_format.cpp): Debian's libtinygltf-dev, a shared
# library, so the WebAssembly build goes without (src/io/gltf_absent.cpp: a clear error instead).
option(WARPKIT_GLTF "glTF 2.0 reading and writing through tinygltf" ON)
if(WARPKIT_GLTF)
  find_package(TinyGLTF REQUIRED)
endif()
# Vectorised global warps (src/warps/global_simd.cpp): Highway's run-time dispatch and SLEEF's
# 1-ulp sin/cos, both optional: without them (the WebAssembly build) the scalar loops run.
option(WARPKIT_SIMD "Vectorise the global warps with Highway and SLEEF where both are found" ON)
set(WARPKIT_HAVE_SIMD OFF)
if(WARPKIT_SIMD AND NOT EMSCRIPTEN)
  find_package(hwy 1.0 CONFIG QUIET)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(SLEEF QUIET sleef>=3.5)
  endif()
  if(hwy_FOUND AND SLEEF_FOUND)
    set(WARPKIT_HAVE_SIMD ON)
  endif()
endif()
message(STATUS "warpkit: vectorised global warps (Highway + SLEEF): ${WARPKIT_HAVE_SIMD}")

include(GNUInstallDirs)

# --- the core library: portable C++17, no platform calls (builds for WebAssembly later) ---
file(GLOB_RECURSE WARPKIT_CORE_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/core/*.cpp ${PROJECT_SOURCE_DIR}/src/curves/*.cpp
  ${PROJECT_SOURCE_DIR}/src/surfaces/*.cpp ${PROJECT_SOURCE_DIR}/src/warps/*.cpp
  ${PROJECT_SOURCE_DIR}/src/mesh/*.cpp ${PROJECT_SOURCE_DIR}/src/implicit/*.cpp
  ${PROJECT_SOURCE_DIR}/src/io/*.cpp)
if(WARPKIT_GLTF)
  list(FILTER WARPKIT_CORE_SOURCES EXCLUDE REGEX "/src/io/gltf_absent\\.cpp$")
else()
  list(FILTER WARPKIT_CORE_SOURCES EXCLUDE REGEX "/src/io/gltf_format\\.cpp$")
endif()
add_library(warpkit ${WARPKIT_CORE_SOURCES})
add_library(warpkit::warpkit ALIAS warpkit)
target_include_directories(warpkit PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(warpkit PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(warpkit PUBLIC WARPKIT_VERSION="${PROJECT_VERSION}")
target_link_libraries(warpkit PUBLIC Eigen3::Eigen PRIVATE nanoflann::nanoflann nlohmann_json::nlohmann_json
  fmt::fmt-header-only FastFloat::fast_float)
if(WARPKIT_GLTF)
  target_link_libraries(warpkit PRIVATE TinyGLTF::TinyGLTF)
endif()
if(OpenMP_CXX_FOUND)
  target_link_libraries(warpkit PUBLIC OpenMP::OpenMP_CXX)
endif()
if(WARPKIT_HAVE_SIMD)
  target_compile_definitions(warpkit PRIVATE WARPKIT_HAVE_SIMD=1)
  target_include_directories(warpkit SYSTEM PRIVATE ${SLEEF_INCLUDE_DIRS})
  target_link_libraries(warpkit PRIVATE hwy::hwy ${SLEEF_LINK_LIBRARIES})
  # No fused multiply-adds: GCC contracts a*b + c into one FMA in Highway's AVX2/AVX-512
  # functions (C++ defaults to -ffp-contract=fast), which rounds once where the scalar loops (and
  # the FMA-less WebAssembly build) round twice; taper and shear must give the scalar's bits.
  # And no new floating-point exceptions: the loops guard 0/0 by choosing the divisor lane by
  # lane (sinc), which clang, assuming no traps, folded back into a plain division (0/0 in the
  # discarded lanes trapped under the tests' feenableexcept); GCC's default -ftrapping-math keeps it.
  set(WARPKIT_SIMD_FP_OPTIONS -ffp-contract=off)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    list(APPEND WARPKIT_SIMD_FP_OPTIONS -ffp-exception-behavior=maytrap)
  endif()
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/warps/global_simd.cpp PROPERTIES
    COMPILE_OPTIONS "${WARPKIT_SIMD_FP_OPTIONS}")
  # SLEEF's AVX2 and AVX-512 sincos, each in a file of its own instruction set (src/warps/
  # sleef_wide.h says why); called only by the matching run-time target.
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
    set_source_files_properties(${PROJECT_SOURCE_DIR}/src/warps/sleef_avx2.cpp PROPERTIES
      COMPILE_OPTIONS "-mavx2;-mfma")
    set_source_files_properties(${PROJECT_SOURCE_DIR}/src/warps/sleef_avx512.cpp PROPERTIES
      COMPILE_OPTIONS "-mavx512f")
  endif()
endif()
target_compile_options(warpkit PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(warpkit PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- the renderer: OSMesa (headless OpenGL) + libpng; optional, never needed by the core ---
if(WARPKIT_RENDER)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  find_package(PNG REQUIRED)
  file(GLOB_RECURSE WARPKIT_RENDER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/render/*.cpp)
  add_library(warpkit_render ${WARPKIT_RENDER_SOURCES})
  add_library(warpkit::render ALIAS warpkit_render)
  target_include_directories(warpkit_render PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # OSMesa's headers only: the library is opened when the first picture is drawn
  # (src/render/gl_api.h), so that programs linking the renderer do not load Mesa's llvmpipe
  # (libLLVM, z3, ICU) at start-up.
  target_include_directories(warpkit_render PRIVATE ${OSMESA_INCLUDE_DIRS})
  # the GL 2 prototypes (glCreateShader, …) whose types gl_api.h takes, in every file alike
  target_compile_definitions(warpkit_render PRIVATE GL_GLEXT_PROTOTYPES=1)
  target_link_libraries(warpkit_render PUBLIC warpkit PRIVATE PNG::PNG ${CMAKE_DL_LIBS})
  target_compile_options(warpkit_render PRIVATE -Wall -Wextra)
endif()

if(WARPKIT_CLI)
  add_subdirectory(apps/warpkit)
  add_subdirectory(examples)
endif()
if(EMSCRIPTEN)
  add_subdirectory(web/core)  # the editor's WebAssembly module (docs/editor.md)
endif()

if(WARPKIT_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WARPKIT_BENCH)
  add_subdirectory(bench)
endif()
if(WARPKIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(WARPKIT_PYTHON AND NOT WARPKIT_SANITIZE)
  add_subdirectory(python)
endif()
add_subdirectory(blender)  # the Blender add-on's zip and tests (docs/blender.md)

# --- install + exported package config: find_package(warpkit) ---
install(TARGETS warpkit EXPORT warpkitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/warpkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT warpkitTargets NAMESPACE warpkit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/warpkit)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/warpkitConfig.cmake.in
  ${PROJECT_BINARY_DIR}/warpkitConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/warpkit)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/warpkitConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/warpkitConfig.cmake ${PROJECT_BINARY_DIR}/warpkitConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/warpkit)
if(WARPKIT_CLI)
  install(TARGETS warpkit_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
