#!/usr/bin/env bash
# Installs every build, test and plotting dependency of tentacle from Debian 12's packages.
# Idempotent: packages already present are left alone. Needs root (or sudo).
set -euo pipefail

# clang + libclang-rt-14-dev (libFuzzer and the sanitizer runtimes, only recommended by clang): scripts/fuzz.sh
packages=(
  build-essential cmake pkg-config clang libclang-rt-14-dev
  libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev libboost-dev
  libcivetweb-dev civetweb
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-dev python3-matplotlib python3-numpy python3-yaml python3-pytest pybind11-dev
)
# the tests' own: Dask distributed (tentacle.sweep on a cluster) and Open MPI (mpirun driving sweep shards)
# and Debian's Chromium for the viewer's browser tests (headless, software WebGL)
if [ "${1:-}" = "--test" ]; then packages+=(python3-distributed openmpi-bin chromium); fi
# Node.js and npm for the viewer's bundle (scripts/build-web.sh): the machine's own when present (some images ship
# a Node.js whose npm conflicts with Debian's npm package), Debian's otherwise
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then packages+=(nodejs npm); fi
# optional: the MuJoCo comparison benchmark (bench/mujoco_chain_benchmark.cpp)
if [ "${TENTACLE_WITH_MUJOCO:-0}" = "1" ]; then packages+=(libmujoco-dev); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
