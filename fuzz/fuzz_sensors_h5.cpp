// The gauge positions of a gauges.h5 (hvi locate --sensors gauges.h5), parsed
// in a child process like the traces.
#include "core/io.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hvi::fuzz::run(data, size, ".h5",
                        [](const auto& p) { hvi::io::read_gauge_sensors_h5(p); });
}
