find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per folder of tests/ (tests/<layer>/*_test.cpp), discovered by ctest.
# Tests reach the source tree (scenarios/, tests/data/) and the CLI through these definitions.
file(GLOB TENTACLE_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${TENTACLE_TEST_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(layer ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
    if(sources)
      set(exe tentacle_${layer}_tests)
      add_executable(${exe} ${sources})
      target_link_libraries(${exe} PRIVATE tentacle_view tentacle_rig tentacle_sweep tentacle_io fmt::fmt nlohmann_json::nlohmann_json yaml-cpp GTest::gtest_main)
      target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      target_compile_definitions(${exe} PRIVATE
        TENTACLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        TENTACLE_CLI="$<TARGET_FILE:tentacle>")
      add_dependencies(${exe} tentacle)
      # one precompiled header (GoogleTest, Eigen, the standard library) for every test executable: built with
      # the first, reused by the others (they share flags and definitions)
      if(TENTACLE_PCH)
        if(NOT TENTACLE_TEST_PCH_TARGET)
          set(TENTACLE_TEST_PCH_TARGET ${exe})
          target_precompile_headers(${exe} PRIVATE ${TENTACLE_PCH_HEADERS} <gtest/gtest.h>)
        else()
          target_precompile_headers(${exe} REUSE_FROM ${TENTACLE_TEST_PCH_TARGET})
        endif()
      endif()
      if(layer STREQUAL "rig_realtime")
        # on the wall clock: alone, so that the other tests' load does not miss its deadlines
        gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
      else()
        gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
      endif()
    endif()
  endif()
endforeach()

# The Python package's tests (tests/python, pytest; unittest classes run too): one ctest entry per file, with
# the build tree's package first on the path, and the interpreter the package was built for.
if(TENTACLE_BUILD_PYTHON AND (NOT TENTACLE_SANITIZE OR TENTACLE_PYTHON_SANITIZER_ENV))
  file(GLOB TENTACLE_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file ${TENTACLE_PYTEST_FILES})
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    # PYTHONDONTWRITEBYTECODE: no __pycache__ in the source tree
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;TENTACLE_CLI=$<TARGET_FILE:tentacle>;TENTACLE_SOURCE_DIR=${PROJECT_SOURCE_DIR};TENTACLE_PLOT_SCRIPT=${PROJECT_BINARY_DIR}/python/tentacle_plot.py;TENTACLE_BUILD_DIR=${PROJECT_BINARY_DIR};TENTACLE_CMAKE=${CMAKE_COMMAND};${TENTACLE_PYTHON_SANITIZER_ENV}")
    # the thread tests measure a speedup on both cores: alone (and not under the sanitizer, whose runtime
    # serialises allocation and distorts timing: there they check the results only)
    if(name STREQUAL "test_threads")
      set_tests_properties(python.${name} PROPERTIES RUN_SERIAL TRUE)
    endif()
  endforeach()
endif()

# The install rules and package config: a downstream project finds, links and runs the installed library.
# (Not under the sanitizer build: the consumer is built without the sanitizer flags.)
if(NOT TENTACLE_SANITIZE)
  add_test(NAME package_find_package_consumer
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/check_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(package_find_package_consumer PROPERTIES TIMEOUT 300)
endif()

# The conformance suite (issue 7 §4): one parameterised suite over plant x dimension x controller x timing x
# lock pattern x scheme (tests/conformance/conformance_*.cpp; not *_test.cpp, so the loop above skips them). Its own
# executable: it replaces the global operator new to count allocations (tests/support/alloc_counter.hpp).
add_executable(tentacle_conformance_suite conformance/conformance_suite.cpp conformance/conformance_alloc_counter.cpp)
target_link_libraries(tentacle_conformance_suite PRIVATE tentacle_io GTest::gtest_main)
target_include_directories(tentacle_conformance_suite PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(tentacle_conformance_suite PRIVATE TENTACLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One ctest entry per check over all cases (about 1400 gtest cases: one process each would cost more than the
# runs); a failing entry's output names the cases. Re-run one with --gtest_filter='*Conformance.<Check>/*<case>*'.
foreach(check EndsAsDocumented SensorsReadTheFreeInterval EnergyOrDecay RecordedTorqueIsApplied ImexMatchesConvergedRk4
        DataMoves NoAllocationInStep PhaseBoundaryAllocations Deterministic)
  add_test(NAME conformance.${check} COMMAND tentacle_conformance_suite --gtest_filter=*Conformance.${check}/*)
  set_tests_properties(conformance.${check} PROPERTIES TIMEOUT 900)
endforeach()
add_test(NAME conformance.harness COMMAND tentacle_conformance_suite --gtest_filter=ConformanceHarness.*)

# The viewer's browser tests (tests/browser/*.test.mjs, node's test runner + playwright-core driving the system
# Chromium on SwiftShader; docs/viewer.md). They need the web bundle in ${PROJECT_BINARY_DIR}/web
# (bash scripts/build-web.sh) and Chromium (a test dependency: a missing browser fails them with a message).
# One at a time: software WebGL takes both cores. Not under the sanitizer build (the browser is not the code under test).
find_program(NODE node)
if(NOT NODE AND NOT TENTACLE_SANITIZE)
  message(FATAL_ERROR "the browser tests need Node.js (node): bash scripts/install-deps.sh --test installs it")
endif()
if(NOT TENTACLE_SANITIZE)
  file(GLOB TENTACLE_BROWSER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/browser/*.test.mjs)
  foreach(file ${TENTACLE_BROWSER_TESTS})
    get_filename_component(name ${file} NAME)
    string(REGEX REPLACE "\\.test\\.mjs$" "" name ${name})
    add_test(NAME browser.${name} COMMAND ${NODE} --test ${file} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(browser.${name} PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE ENVIRONMENT
      "TENTACLE_CLI=$<TARGET_FILE:tentacle>;TENTACLE_SOURCE_DIR=${PROJECT_SOURCE_DIR};TENTACLE_WEB_DIR=${PROJECT_BINARY_DIR}/web")
  endforeach()
endif()
