#!/usr/bin/env bash
# Installs a configured build tree into a scratch prefix and builds and runs
# tests/install/consumer against it with find_package(hvi): the exported targets, their
# include paths and their dependencies must be complete without the source tree.
# Usage: check_install.sh BUILD_DIR SCRATCH_DIR
set -euo pipefail
build=$1
scratch=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
test -f "$scratch/prefix/lib/cmake/hvi/hviConfig.cmake"
test -f "$scratch/prefix/include/hvi/sim/sph/solver.hpp"
cmake -S "$here/consumer" -B "$scratch/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$scratch/prefix" -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
cmake --build "$scratch/build" >/dev/null
"$scratch/build/hvi_consumer"
