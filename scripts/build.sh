#!/usr/bin/env bash
# Installs the Debian dependencies and builds hvi in build/release (or $HVI_BUILD_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build_dir=${HVI_BUILD_DIR:-build/release}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHVI_WERROR=ON "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
