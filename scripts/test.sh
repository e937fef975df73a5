#!/usr/bin/env bash
# The whole default test suite: release build (warnings as errors) and all its
# default tests, then an ASan+UBSan build of the libraries and their tests (no
# command, end-to-end tests, benchmarks or heavy studies: -DHVI_APPS=OFF
# -DHVI_BENCH=OFF -DHVI_HEAVY_TESTS=OFF), which keeps CI within its budget on a
# slow 2-core machine; the end-to-end tests run in the release tree, and so do the MPI ones
# (tests/e2e/mpi_cli_test.cpp under mpirun: the sanitizer build links no MPI, -DHVI_MPI=OFF). Last, every
# reader is fuzzed with libFuzzer for ${HVI_FUZZ_SECONDS:-6} s (scripts/fuzz.sh). Heavy studies
# (ctest label "heavy") are left out; run them with: ctest --test-dir build/release -L heavy
# Each phase prints its wall time; compiles go through ccache.
set -euo pipefail
cd "$(dirname "$0")/.."
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}  # ctest runs two tests at a time on 2 cores
start=$SECONDS
phase() { echo "== hvi test.sh: $1 done after $((SECONDS - start)) s"; }
bash scripts/build.sh
phase "release build"
ctest --test-dir build/release -LE heavy --output-on-failure -j2 --timeout 900
phase "release tests"
if [ "${HVI_SKIP_SANITIZE:-0}" != 1 ]; then
  cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHVI_WERROR=ON \
    -DHVI_SANITIZE=ON -DHVI_APPS=OFF -DHVI_BENCH=OFF -DHVI_HEAVY_TESTS=OFF -DHVI_UNITY=ON -DHVI_MPI=OFF \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
    -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
  cmake --build build/sanitize -j"$(nproc --all)"
  phase "sanitizer build"
  # As in scripts/fuzz.sh: malloc may return NULL (HDF5 checks it, as in a release build,
  # for the corrupt sizes of tests/fuzz-regressions) and libhdf5's own leak on a failed
  # string read is suppressed.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1 \
    LSAN_OPTIONS=suppressions=$PWD/fuzz/lsan.supp \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/sanitize -LE "heavy|nosanitize" --output-on-failure -j2 --timeout 1200
  phase "sanitizer tests"
fi
if [ "${HVI_SKIP_FUZZ:-0}" != 1 ]; then
  HVI_FUZZ_SECONDS=${HVI_FUZZ_SECONDS:-6} bash scripts/fuzz.sh
  phase "fuzzing"
fi
