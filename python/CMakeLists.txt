# The Python package tentacle (docs/python.md): the pure Python of python/tentacle/ plus the pybind11 extension
# tentacle._tentacle (python/src/*.cpp) over tentacle::io.
#
# Build tree: ${CMAKE_BINARY_DIR}/python/ holds tentacle/ (the .py files, copied at build time and kept in sync,
# and _tentacle*.so) and tentacle_plot.py (the script of `tentacle plot`, beside the package it imports), so
#   PYTHONPATH=build/python /usr/bin/python3 -c "import tentacle"
# Install: the component `python` (excluded from a full install, whose prefix it ignores) puts the package in
# TENTACLE_PYTHON_INSTALL_DIR, by default the interpreter's platlib (as root /usr/local/lib/python3.11/
# dist-packages; not Python3_SITEARCH, which is dpkg's):  cmake --install build --component python
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 CONFIG REQUIRED)

set(TENTACLE_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python)

# ---- the extension -----------------------------------------------------------------------------
# Link-time optimisation of the bindings through CMake's IPO (GCC: -flto=auto, LTRANS jobs in parallel and no
# "serial compilation" warning) rather than pybind11's plain -flto; none in Debug and RelWithDebInfo, as pybind11.
if(NOT DEFINED CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT ipo_ok LANGUAGES CXX)
  if(ipo_ok AND CMAKE_BUILD_TYPE MATCHES "^(Release|MinSizeRel)$")
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  else()
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
  endif()
endif()
file(GLOB TENTACLE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_tentacle ${TENTACLE_PYTHON_SOURCES})
target_link_libraries(_tentacle PRIVATE tentacle_sweep tentacle_io Python3::NumPy)
target_compile_definitions(_tentacle PRIVATE TENTACLE_VERSION="${PROJECT_VERSION}")
tentacle_pch(_tentacle <pybind11/pybind11.h> <pybind11/stl.h> <pybind11/numpy.h>)
set_target_properties(_tentacle PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TENTACLE_PYTHON_BUILD_DIR}/tentacle)
tentacle_set_warnings(_tentacle)  # pybind11's and Python's headers come in as system headers: no noise

# ---- the pure Python, copied into the build tree -------------------------------------------------
# The glob is re-checked at every build (CONFIGURE_DEPENDS): a new file is copied, an edited one re-copied,
# and the copy of a removed one deleted at the re-configure it triggers.
file(GLOB_RECURSE TENTACLE_PYTHON_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/tentacle
  ${CMAKE_CURRENT_SOURCE_DIR}/tentacle/*.py ${CMAKE_CURRENT_SOURCE_DIR}/tentacle/*.pyi
  ${CMAKE_CURRENT_SOURCE_DIR}/tentacle/py.typed)
list(FILTER TENTACLE_PYTHON_FILES EXCLUDE REGEX "(^|/)__pycache__/")
file(GLOB_RECURSE copied RELATIVE ${TENTACLE_PYTHON_BUILD_DIR}/tentacle
  ${TENTACLE_PYTHON_BUILD_DIR}/tentacle/*.py ${TENTACLE_PYTHON_BUILD_DIR}/tentacle/*.pyi
  ${TENTACLE_PYTHON_BUILD_DIR}/tentacle/py.typed)
foreach(f ${copied})
  if(NOT f IN_LIST TENTACLE_PYTHON_FILES)
    file(REMOVE ${TENTACLE_PYTHON_BUILD_DIR}/tentacle/${f})
  endif()
endforeach()
set(outputs)
foreach(f ${TENTACLE_PYTHON_FILES} ../tentacle_plot.py)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/tentacle/${f})
  cmake_path(NORMAL_PATH src)
  set(dst ${TENTACLE_PYTHON_BUILD_DIR}/tentacle/${f})
  cmake_path(NORMAL_PATH dst)
  add_custom_command(OUTPUT ${dst} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${dst} DEPENDS ${src} VERBATIM)
  list(APPEND outputs ${dst})
endforeach()
add_custom_target(tentacle_python_files ALL DEPENDS ${outputs})
# `--target _tentacle` gives an importable package; the CLI's `tentacle plot` runs the build tree's script
add_dependencies(_tentacle tentacle_python_files)
add_dependencies(tentacle tentacle_python_files)

# ---- install (component python) ----------------------------------------------------------------
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
  OUTPUT_VARIABLE platlib OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(TENTACLE_PYTHON_INSTALL_DIR "${platlib}" CACHE PATH
  "Where `cmake --install --component python` puts the package tentacle (default: the interpreter's platlib)")
# a clean replace: no file of an earlier install (a module since removed) stays importable
install(CODE "file(REMOVE_RECURSE \"\$ENV{DESTDIR}${TENTACLE_PYTHON_INSTALL_DIR}/tentacle\")"
  COMPONENT python EXCLUDE_FROM_ALL)
install(TARGETS _tentacle LIBRARY DESTINATION ${TENTACLE_PYTHON_INSTALL_DIR}/tentacle
  COMPONENT python EXCLUDE_FROM_ALL)
install(DIRECTORY tentacle/ DESTINATION ${TENTACLE_PYTHON_INSTALL_DIR}/tentacle
  COMPONENT python EXCLUDE_FROM_ALL
  FILES_MATCHING PATTERN "*.py" PATTERN "*.pyi" PATTERN "py.typed" PATTERN "__pycache__" EXCLUDE)

# ---- the sanitizer build -------------------------------------------------------------------------
# The extension is built with ASan + UBSan (the top-level flags); loaded into the unsanitized interpreter it
# needs their runtimes preloaded, ASan's first. TENTACLE_PYTHON_SANITIZER_ENV is empty when the compiler has
# no shared runtimes (clang links them statically): then tests/CMakeLists.txt leaves the Python tests out.
set(TENTACLE_PYTHON_SANITIZER_ENV "" PARENT_SCOPE)
if(TENTACLE_SANITIZE)
  set(preload)
  foreach(lib libasan.so libubsan.so)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${lib}
      OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(IS_ABSOLUTE "${path}" AND EXISTS "${path}")
      list(APPEND preload ${path})
    endif()
  endforeach()
  list(LENGTH preload n)
  if(n EQUAL 2)
    list(JOIN preload ":" preload)
    # CPython leaks by design (interned objects, module state at exit): no leak check in the interpreter
    set(TENTACLE_PYTHON_SANITIZER_ENV "LD_PRELOAD=${preload}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1" "TENTACLE_SANITIZED=1"
      PARENT_SCOPE)
    target_compile_definitions(tentacle PRIVATE TENTACLE_PLOT_PRELOAD="${preload}")
  else()
    message(STATUS "tentacle: no shared ASan/UBSan runtimes of ${CMAKE_CXX_COMPILER}: the Python tests and "
                   "`tentacle plot` do not run in this sanitizer build")
  endif()
endif()
