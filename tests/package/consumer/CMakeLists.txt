# A downstream project: find_package(tentacle) from an install prefix, link tentacle::core and tentacle::io.
cmake_minimum_required(VERSION 3.25)
project(tentacle_consumer CXX)
find_package(tentacle 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tentacle::io)
# docs/library.md's example, built against the installed package like any user's program
add_executable(library_example ${CMAKE_CURRENT_SOURCE_DIR}/../../../examples/library_example.cpp)
target_link_libraries(library_example PRIVATE tentacle::io)
