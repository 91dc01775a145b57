#!/usr/bin/env bash
# Installs every dependency (Debian 12, as root), builds tentacle (Release) and runs the embedded default
# scenario, the paper's Sequence 1, into ./tentacle-out (resolved.yaml, timeseries.csv, shapes.csv,
# summary.json) and makes its figures (tentacle-out/figures/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/tentacle run --out tentacle-out --force --plot  # --force: replace the previous setup run
