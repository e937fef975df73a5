#include "fuzz/fuzz_support.hpp"
#include "vallen/vallen.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hvi::fuzz::run(data, size, ".pridb",
                        [](const auto& p) { hvi::vallen::read_pridb_hits(p); });
}
