# libFuzzer targets (TENTACLE_FUZZ=ON, clang only; scripts/fuzz.sh builds and runs them).
# Each target compiles only the sources it needs, instrumented with -fsanitize=fuzzer,address,undefined,
# so the fuzz build stays small (a minute or two on CI) and leaves the library targets alone.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TENTACLE_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(TENTACLE_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g1 -O1)

# scenario_fuzzer: the scenario loader, --set overrides, validate(), and the to_yaml round trip
add_executable(scenario_fuzzer
  scenario_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/src/io/scenario_yaml.cpp
  ${PROJECT_SOURCE_DIR}/src/io/yaml_read.cpp
  ${PROJECT_SOURCE_DIR}/src/io/yaml_write.cpp
  ${PROJECT_SOURCE_DIR}/src/io/yaml_detail.cpp
  ${PROJECT_SOURCE_DIR}/src/io/overrides.cpp
  ${PROJECT_SOURCE_DIR}/src/scenario/validate.cpp
  ${PROJECT_SOURCE_DIR}/src/scenario/checks.cpp
  ${PROJECT_SOURCE_DIR}/src/core/diagnostics.cpp
  ${PROJECT_SOURCE_DIR}/src/plant/chain/chain_from_spec.cpp
  ${PROJECT_SOURCE_DIR}/src/plant/chain/validate.cpp
  ${PROJECT_SOURCE_DIR}/src/plant/chain/compile.cpp
  ${PROJECT_SOURCE_DIR}/src/plant/loads.cpp
  ${PROJECT_SOURCE_DIR}/src/plant/contact_objects.cpp
  ${PROJECT_SOURCE_DIR}/src/sensing/sensing_domain.cpp)
target_include_directories(scenario_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(scenario_fuzzer PRIVATE Eigen3::Eigen yaml-cpp)
target_compile_options(scenario_fuzzer PRIVATE ${TENTACLE_FUZZ_FLAGS})
target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

# rig_packet_fuzzer: the rig link's packet decoders on arbitrary bytes, and the re-encoding of what they accept
add_executable(rig_packet_fuzzer
  rig_packet_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/src/rig/packet.cpp
  ${PROJECT_SOURCE_DIR}/src/rig/frames.cpp)
target_include_directories(rig_packet_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(rig_packet_fuzzer PRIVATE ${TENTACLE_FUZZ_FLAGS})
target_link_options(rig_packet_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
