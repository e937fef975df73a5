#!/usr/bin/env bash
# Fuzzes every reader (fuzz/fuzz_*.cpp) with libFuzzer from Debian's clang:
# builds them in build/fuzz, replays the kept crash inputs of
# tests/fuzz-regressions/<target>/, then runs each target for
# ${HVI_FUZZ_SECONDS:-20} s from its seed corpus fuzz/corpus/<target>/ (new
# inputs go to build/fuzz/corpus/<target>/, two targets at a time). A crash,
# sanitizer report, leak or 10 s hang fails the script; libFuzzer leaves the
# input as build/fuzz/crash-* (add it to tests/fuzz-regressions/<target>/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHVI_FUZZ=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
cmake --build build/fuzz -j"$(nproc --all)"
seconds=${HVI_FUZZ_SECONDS:-20}
# A fixed seed, so a finding in CI is the same finding on a laptop.
seed=${HVI_FUZZ_SEED:-1}
# fuzz_*_in_process targets explore the parsing libraries themselves, without
# the child process the command parses in (core/isolate.hpp); their findings
# are contained, so they run only when named: HVI_FUZZ_TARGETS="fuzz_x fuzz_y".
targets=${HVI_FUZZ_TARGETS:-$(cd fuzz && ls fuzz_*.cpp | sed 's/\.cpp$//' | grep -v '_in_process$')}
# allocator_may_return_null: HDF5 sizes its metadata from the file and checks malloc for
# NULL, which is what a release build gets for a corrupt 2^51-byte request.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/fuzz/lsan.supp
for t in $targets; do
  name=${t#fuzz_}
  name=${name%_in_process}
  if compgen -G "tests/fuzz-regressions/$name/*" >/dev/null; then
    "build/fuzz/fuzz/$t" -timeout=10 -rss_limit_mb=2048 tests/fuzz-regressions/"$name"/* 2>/dev/null ||
      { echo "fuzz: $t fails on a kept regression input"; exit 1; }
  fi
done
run_one() {
  local t=$1 name=${1#fuzz_}
  name=${name%_in_process}
  mkdir -p "build/fuzz/corpus/$name" "build/fuzz/log"
  if ! (cd build/fuzz && "./fuzz/$t" -seed="$seed" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -max_len=65536 -print_final_stats=1 "corpus/$name" "../../fuzz/corpus/$name" \
        >"log/$t.log" 2>&1); then
    echo "fuzz: $t found a problem:"; tail -40 "build/fuzz/log/$t.log"; return 1
  fi
  echo "fuzz: $t clean: $(grep -E 'stat::number_of_executed_units' "build/fuzz/log/$t.log" | awk '{print $2}') inputs in ${seconds} s"
}
export -f run_one
export seconds seed
printf '%s\n' $targets | xargs -P "$(nproc --all)" -I{} bash -c 'run_one {}'
