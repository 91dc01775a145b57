#!/usr/bin/env bash
# Installs every dependency (Debian 12, as root), builds tentacle (Release) and runs the embedded default
# scenario, the paper's Sequence 1, into ./tentacle-out (resolved.yaml, timeseries.csv, shapes.csv,
# summary.json) and makes its figures (tentacle-out/figures/). Installs the Python package, so that afterwards
# `python3 -c "import tentacle"` works from any directory (docs/python.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# the viewer's front end (npm ci of the pinned packages, then the bundle into build/web; docs/viewer.md)
bash scripts/build-web.sh build/web
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
# the Python package tentacle into Debian's python3 (its platlib, /usr/local/lib/python3.11/dist-packages as root)
cmake --install build --component python
./build/tentacle run --out tentacle-out --force --plot  # --force: replace the previous setup run
