// The command's HDF5 reader: libhdf5 parses in a child process, so whatever
// the bytes do to the library, this must return or throw InputError, in time.
#include "core/io.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hvi::fuzz::run(data, size, ".h5", [](const auto& p) { hvi::io::read_traces_h5(p); });
}
