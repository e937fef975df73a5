#!/usr/bin/env bash
# Installs the Debian dependencies and builds hvi in build/release (or $HVI_BUILD_DIR).
# Compiles go through ccache, so a rebuild of unchanged sources is a cache hit.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build_dir=${HVI_BUILD_DIR:-build/release}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHVI_WERROR=ON -DHVI_UNITY=ON \
  -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache "$@" >/dev/null
# nproc --all: plain nproc obeys OMP_NUM_THREADS, which test.sh sets to 1 for the tests.
cmake --build "$build_dir" -j"$(nproc --all)"
