// Explores libhdf5 itself (not run by CI): the same reader without the child
// process, so the fuzzer sees the library's coverage and its crashes. Every
// finding is a libhdf5 1.10 failure that read_traces_h5 contains; the ones hvi
// can catch first (docs/robustness.md) get a check in core/io.cpp and a kept
// input in tests/fuzz-regressions/traces_h5/.
#include "core/io.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hvi::fuzz::run(data, size, ".h5",
                        [](const auto& p) { hvi::io::read_traces_h5_in_process(p); });
}
