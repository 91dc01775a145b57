#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (-fsanitize=fuzzer,address,undefined) in build-fuzz/
# and runs each for a bounded time; exits non-zero on any finding (crash, sanitizer report, timeout,
# out-of-memory, a broken round trip). Findings are left as build-fuzz/findings/<target>/crash-* etc.:
# turn each into a regression case (tests/data/bad/*.yaml with '# expect:' lines, or a unit test).
#
#   scripts/fuzz.sh [seconds per target, default 60]     (FUZZ_JOBS=n runs n workers per target)
# The run starts from the committed corpus fuzz/corpus/<target>/ plus the seeds (scenarios/, tests/data/bad/;
# rig_packet: valid packets written by fuzz/rig_packet_seeds.cpp);
# new interesting inputs go to build-fuzz/corpus/<target>/ (merge the small ones into fuzz/corpus/ by hand).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
jobs="${FUZZ_JOBS:-1}"
build=build-fuzz
CXX_FUZZ="${CXX_FUZZ:-$(command -v clang++ || command -v clang++-14 || true)}"
if [ -z "$CXX_FUZZ" ]; then echo "fuzz: clang++ not found (scripts/install-deps.sh installs clang)" >&2; exit 1; fi

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$CXX_FUZZ" \
  -DTENTACLE_FUZZ=ON -DTENTACLE_BUILD_TESTS=OFF -DTENTACLE_BUILD_BENCHMARKS=OFF >/dev/null
targets=(scenario_fuzzer rig_packet_fuzzer)
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"

status=0
for t in "${targets[@]}"; do
  name="${t%_fuzzer}"
  work="$build/corpus/$name"; findings="$build/findings/$name"
  mkdir -p "$work" "$findings"
  seeds=("fuzz/corpus/$name")
  if [ "$name" = scenario ]; then seeds+=(scenarios tests/data/bad); fi
  # directories of seeds: scenarios/ has subfolders, libFuzzer reads one level, so list the files
  seed_dir="$build/seeds/$name"; rm -rf "$seed_dir"; mkdir -p "$seed_dir"
  find "${seeds[@]}" -type f | while read -r f; do
    cp "$f" "$seed_dir/$(echo "$f" | tr '/' '_')"
  done
  echo "fuzz: $t for ${seconds} s ($(ls "$seed_dir" | wc -l) seeds)"
  log="$build/$t.log"
  parallel=(); if [ "$jobs" -gt 1 ]; then parallel=(-jobs="$jobs" -workers="$jobs"); fi
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "$build/fuzz/$t" "$work" "$seed_dir" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix="$findings/" "${parallel[@]}" -print_final_stats=1 \
      >"$log" 2>&1; then
    echo "fuzz: $t FAILED (see $log and $findings/)" >&2
    tail -n 40 "$log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|cov:" "$log" | tail -n 2
    echo "fuzz: $t ok"
  fi
done
exit "$status"
