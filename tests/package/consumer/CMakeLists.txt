# A project outside warpkit that finds the installed package, as a user's would.
cmake_minimum_required(VERSION 3.21)
project(warpkit_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(warpkit 0.1 REQUIRED)
add_executable(consumer ${EXAMPLE_SOURCE})
target_link_libraries(consumer PRIVATE warpkit::warpkit)
# Every public header at once, as issue 9 asks: warpkit/warpkit.h.
add_executable(umbrella ${CMAKE_CURRENT_SOURCE_DIR}/umbrella.cpp)
target_link_libraries(umbrella PRIVATE warpkit::warpkit)
