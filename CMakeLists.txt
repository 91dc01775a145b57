cmake_minimum_required(VERSION 3.25)
project(tentacle VERSION 0.1.0 LANGUAGES CXX)

# ---- options -------------------------------------------------------------------------------
option(TENTACLE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TENTACLE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TENTACLE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TENTACLE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(TENTACLE_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; scripts/fuzz.sh)" OFF)
option(TENTACLE_PCH "Precompile the heavy external headers (Eigen, the standard library; GoogleTest in the tests)" ON)
option(TENTACLE_BUILD_PYTHON "Build the Python package tentacle (python/: pybind11 extension + pure Python)" ON)
# Debian's interpreter carries python3-numpy and python3-matplotlib (scripts/install-deps.sh); another python3
# earlier on PATH (pyenv) may not, and FindPython3 would pick it. -DPython3_EXECUTABLE=... overrides.
if(TENTACLE_BUILD_PYTHON AND NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python 3 interpreter of the package and its tests")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(cmake/warnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

if(TENTACLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Precompiled headers: Eigen and the standard library are most of every translation unit's parse (a test file
# preprocesses to about 190k lines); one PCH per library target cuts the build on CI's two cores. Only external
# headers go in, so a project header that forgets an include still fails to compile in the library's own files.
set(TENTACLE_PCH_HEADERS <Eigen/Dense> <Eigen/Geometry> <algorithm> <array> <cmath> <cstdint> <memory> <span>
    <string> <string_view> <vector>)
function(tentacle_pch target)
  if(TENTACLE_PCH)
    target_precompile_headers(${target} PRIVATE ${TENTACLE_PCH_HEADERS} ${ARGN})
  endif()
endfunction()

# ---- tentacle::core: kinematics, plants, sensing, control, scenario rules, simulation (Eigen only)
file(GLOB TENTACLE_CORE_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/kinematics/*.cpp src/plant/*.cpp src/plant/*/*.cpp src/sensing/*.cpp
  src/control/*.cpp src/sim/*.cpp src/scenario/*.cpp)
add_library(tentacle_core ${TENTACLE_CORE_SOURCES})
add_library(tentacle::core ALIAS tentacle_core)
set_target_properties(tentacle_core PROPERTIES EXPORT_NAME core OUTPUT_NAME tentacle_core)
target_include_directories(tentacle_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tentacle_core PUBLIC Eigen3::Eigen)
target_compile_features(tentacle_core PUBLIC cxx_std_20)
tentacle_set_warnings(tentacle_core)
tentacle_pch(tentacle_core)

# ---- tentacle::io: scenario files, outputs (yaml-cpp, fmt, nlohmann-json) --------------------
file(GLOB TENTACLE_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
add_library(tentacle_io ${TENTACLE_IO_SOURCES})
add_library(tentacle::io ALIAS tentacle_io)
set_target_properties(tentacle_io PROPERTIES EXPORT_NAME io OUTPUT_NAME tentacle_io)
target_link_libraries(tentacle_io PUBLIC tentacle_core PRIVATE yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(tentacle_io PRIVATE TENTACLE_VERSION="${PROJECT_VERSION}")
tentacle_set_warnings(tentacle_io)
tentacle_pch(tentacle_io)

# ---- tentacle::rig: the control runtime, the rig link (UDP), faults, the simulated rig (POSIX) -----------
file(GLOB TENTACLE_RIG_SOURCES CONFIGURE_DEPENDS src/rig/*.cpp)
find_package(Threads REQUIRED)
add_library(tentacle_rig ${TENTACLE_RIG_SOURCES})
add_library(tentacle::rig ALIAS tentacle_rig)
set_target_properties(tentacle_rig PROPERTIES EXPORT_NAME rig OUTPUT_NAME tentacle_rig)
target_link_libraries(tentacle_rig PUBLIC tentacle_io Threads::Threads PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
tentacle_set_warnings(tentacle_rig)
tentacle_pch(tentacle_rig)

# ---- tentacle::sweep: sweeps and Monte Carlo over scenarios (plans, tasks, the process pool, results) -------
# Boost (header-only, Debian's default libboost-dev): the Sobol sequence's direction numbers (boost/random/sobol.hpp)
file(GLOB TENTACLE_SWEEP_SOURCES CONFIGURE_DEPENDS src/sweep/*.cpp)
find_package(Boost 1.72 REQUIRED)
add_library(tentacle_sweep ${TENTACLE_SWEEP_SOURCES})
add_library(tentacle::sweep ALIAS tentacle_sweep)
set_target_properties(tentacle_sweep PROPERTIES EXPORT_NAME sweep OUTPUT_NAME tentacle_sweep)
target_link_libraries(tentacle_sweep PUBLIC tentacle_io PRIVATE Boost::headers yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)
tentacle_set_warnings(tentacle_sweep)
tentacle_pch(tentacle_sweep)

# ---- tentacle::view: the browser viewer's server (recorded runs, live streaming, export; civetweb) ---------
# civetweb: Debian's libcivetweb-dev (its CMake config needs the civetweb package too); else pkg-config
file(GLOB TENTACLE_VIEW_SOURCES CONFIGURE_DEPENDS src/view/*.cpp)
find_package(civetweb CONFIG QUIET)
add_library(tentacle_view ${TENTACLE_VIEW_SOURCES})
add_library(tentacle::view ALIAS tentacle_view)
set_target_properties(tentacle_view PROPERTIES EXPORT_NAME view OUTPUT_NAME tentacle_view)
if(TARGET civetweb::civetweb)
  target_link_libraries(tentacle_view PRIVATE civetweb::civetweb)
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CIVETWEB REQUIRED civetweb)
  target_include_directories(tentacle_view PRIVATE ${CIVETWEB_INCLUDE_DIRS})
  target_link_libraries(tentacle_view PRIVATE ${CIVETWEB_LINK_LIBRARIES})
endif()
# the package config finds civetweb's config again for consumers of the static library
if(TARGET civetweb::civetweb)
  set(TENTACLE_FIND_CIVETWEB "find_dependency(civetweb CONFIG)")
else()
  set(TENTACLE_FIND_CIVETWEB "")
endif()
target_link_libraries(tentacle_view PUBLIC tentacle_io tentacle_rig Threads::Threads
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
tentacle_set_warnings(tentacle_view)
tentacle_pch(tentacle_view)

# ---- the CLI ---------------------------------------------------------------------------------
file(GLOB TENTACLE_CLI_SOURCES CONFIGURE_DEPENDS apps/tentacle/*.cpp)
# `tentacle plot` from the build tree: the copy of the script beside the built package it imports (python/);
# without the Python build, the source tree's, which imports an installed package
if(TENTACLE_BUILD_PYTHON)
  set(TENTACLE_PLOT_SCRIPT_BUILD ${CMAKE_CURRENT_BINARY_DIR}/python/tentacle_plot.py)
else()
  set(TENTACLE_PLOT_SCRIPT_BUILD ${CMAKE_CURRENT_SOURCE_DIR}/python/tentacle_plot.py)
endif()
add_executable(tentacle ${TENTACLE_CLI_SOURCES})
target_link_libraries(tentacle PRIVATE tentacle_view tentacle_rig tentacle_sweep tentacle_io fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(tentacle PRIVATE TENTACLE_VERSION="${PROJECT_VERSION}"
  TENTACLE_PLOT_SCRIPT_BUILD="${TENTACLE_PLOT_SCRIPT_BUILD}"
  TENTACLE_PLOT_SCRIPT_RELATIVE="${CMAKE_INSTALL_DATADIR}/tentacle/tentacle_plot.py"
  TENTACLE_WEB_DIR_BUILD="${PROJECT_BINARY_DIR}/web"
  TENTACLE_WEB_DIR_RELATIVE="${CMAKE_INSTALL_DATADIR}/tentacle/web")
tentacle_set_warnings(tentacle)
tentacle_pch(tentacle)

# ---- the Python package: build/python/tentacle/ (importable with PYTHONPATH=build/python) -----------
if(TENTACLE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# ---- tests and benchmarks --------------------------------------------------------------------
if(TENTACLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TENTACLE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(TENTACLE_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install rules and package config ----------------------------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS tentacle_core tentacle_io tentacle_rig tentacle_sweep tentacle_view EXPORT tentacleTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS tentacle RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# the script of `tentacle plot`; it imports the package tentacle.plot, installed by python/CMakeLists.txt
install(FILES python/tentacle_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/tentacle)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tentacle/scenarios)
# the viewer's bundle (scripts/build-web.sh builds it into build/web), when built
install(DIRECTORY ${PROJECT_BINARY_DIR}/web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tentacle/web OPTIONAL
  FILES_MATCHING PATTERN "*.html" PATTERN "*.js" PATTERN "*.css")
install(EXPORT tentacleTargets NAMESPACE tentacle:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tentacle)
configure_package_config_file(cmake/tentacleConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tentacleConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tentacle)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tentacleConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tentacleConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/tentacleConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tentacle)
