# Included after project() in the WebAssembly build (CMAKE_PROJECT_INCLUDE, see the Makefile's
# `wasm` target): Debian's header-only packages (Eigen, nanoflann, nlohmann-json, {fmt},
# fast_float) are used from the host's /usr where they are installed, without copies.
#  - find_package looks in the host prefixes too (the Emscripten toolchain re-roots every search
#    into its sysroot).
#  - {fmt}'s config lives under the host's multiarch libdir and refuses a 32-bit project (its
#    compiled libfmt is 64-bit); we use only its header-only target, so find_package(fmt) is
#    redirected (CMake's package redirects, 3.24) to the same Debian targets file.
#  - /usr/include is searched after the sysroot's C/C++ headers (-idirafter) and dropped from the
#    targets' -isystem lists, so the host's glibc headers never shadow musl's.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
file(GLOB _warpkit_fmt_targets /usr/lib/*/cmake/fmt/fmt-targets.cmake)
if(_warpkit_fmt_targets)
  list(GET _warpkit_fmt_targets 0 _warpkit_fmt_targets)
  file(WRITE ${CMAKE_FIND_PACKAGE_REDIRECTS_DIR}/fmt-config.cmake
    "if(NOT TARGET fmt::fmt-header-only)\n  include(${_warpkit_fmt_targets})\nendif()\n")
endif()
list(APPEND CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES /usr/include)
add_compile_options(-idirafter /usr/include -fexceptions)
# Bit for bit with the native build: Eigen sums a fixed-size reduction (a Vec3's dot or norm) as
# (x0 + x1) + x2 with SSE2 (x86-64) but, unrolled without SIMD, as x0 + (x1 + x2); the last bit
# of a distance then differs (e.g. a wire's falloff on a slanted segment). Without unrolling its
# scalar loop sums left to right, the SSE2 order for 3-vectors (docs/editor.md, "What is checked").
add_compile_definitions(EIGEN_UNROLLING_LIMIT=0)
add_link_options(-fexceptions)
# -O2: the deform loops gain nothing measurable from -O3 here, and -O2 compiles faster.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
