#!/usr/bin/env bash
# Installs what the tests need (Debian 12, as root), builds and runs the whole test suite with ctest.
#   bash scripts/test.sh             Release build in build/
#   bash scripts/test.sh --sanitize  Debug build with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --test
dir=build
flags=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  # Debug keeps every assertion (Eigen's size checks too); -O1 keeps ASan's usual speed (at -O0 the Eigen-heavy
  # chain tests run 20x slower); -g1 (line tables: the sanitizers' stack traces name functions, files and lines)
  # compiles in half the time of -g, whose debug information for Eigen's templates dominates the build
  flags=(-DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-g1 -O1" -DTENTACLE_SANITIZE=ON -DTENTACLE_BUILD_BENCHMARKS=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
# the viewer's bundle, which the browser tests load (build/web; the sanitizer build runs no browser test)
if [ "$dir" = build ]; then bash scripts/build-web.sh build/web; fi
cmake -S . -B "$dir" "${flags[@]}"
cmake --build "$dir" -j"$(nproc)"
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)"
