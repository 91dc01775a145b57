find_package(benchmark REQUIRED)
# One Google Benchmark program per bench/*_benchmark.cpp.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
# The MuJoCo comparison is optional: built only when MuJoCo (Debian libmujoco-dev) is installed.
list(FILTER bench_sources EXCLUDE REGEX "mujoco_[^/]*_benchmark\\.cpp$")
# The rig loop benchmark is a plain program (a loop over wall time, not Google Benchmark): its own rule below.
list(FILTER bench_sources EXCLUDE REGEX "rig_loop_benchmark\\.cpp$")
# The sweep benchmark is a plain program too (whole sweeps over wall time): its own rule below.
list(FILTER bench_sources EXCLUDE REGEX "sweep_benchmark\\.cpp$")
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tentacle_io benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE TENTACLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The rig runtime's per-period paths (codec, control_once, the law, loopback UDP): Google Benchmark, on tentacle_rig
target_link_libraries(rig_path_benchmark PRIVATE tentacle_rig)

# The fixed-rate loop of the rig runtime: period jitter and missed deadlines under enter_realtime (POSIX)
add_executable(rig_loop_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/rig_loop_benchmark.cpp)
target_link_libraries(rig_loop_benchmark PRIVATE tentacle_rig fmt::fmt)

# Sweeps (issue 12): tasks per second per core on the Sequence 1 gain map, overhead per task, speedup 1 -> 2 jobs
add_executable(sweep_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/sweep_benchmark.cpp)
target_link_libraries(sweep_benchmark PRIVATE tentacle_sweep fmt::fmt)

find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  add_executable(mujoco_chain_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_chain_benchmark.cpp)
  target_include_directories(mujoco_chain_benchmark PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(mujoco_chain_benchmark PRIVATE tentacle_io benchmark::benchmark ${MUJOCO_LIBRARY})
else()
  message(STATUS "MuJoCo not found: bench/mujoco_chain_benchmark.cpp is not built")
endif()

# The whole-process benchmark runs the real CLI (bench/process_benchmark.cpp)
if(TARGET process_benchmark AND TARGET tentacle)
  target_compile_definitions(process_benchmark PRIVATE TENTACLE_CLI_PATH="$<TARGET_FILE:tentacle>")
  add_dependencies(process_benchmark tentacle)
endif()
