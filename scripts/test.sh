#!/usr/bin/env bash
# The whole default test suite: release build (warnings as errors) and its tests,
# then an ASan+UBSan build and its tests. Heavy studies (ctest label "heavy")
# are left out; run them with: ctest --test-dir build/release -L heavy
set -euo pipefail
cd "$(dirname "$0")/.."
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}  # ctest runs two tests at a time on 2 cores
bash scripts/build.sh
ctest --test-dir build/release -LE heavy --output-on-failure -j2 --timeout 900
if [ "${HVI_SKIP_SANITIZE:-0}" != 1 ]; then
  cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHVI_WERROR=ON \
    -DHVI_SANITIZE=ON -DHVI_BENCH=OFF >/dev/null
  cmake --build build/sanitize -j"$(nproc)"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/sanitize -LE "heavy|nosanitize" --output-on-failure -j2 --timeout 1200
fi
