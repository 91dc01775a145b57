find_package(benchmark REQUIRED)
# One Google Benchmark program per bench/*_benchmark.cpp.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tentacle_io benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE TENTACLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
