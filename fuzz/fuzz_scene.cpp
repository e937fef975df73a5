#include "fuzz/fuzz_support.hpp"
#include "sim/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hvi::fuzz::run(data, size, ".toml", [](const auto& p) { hvi::sim::load_scene(p); });
}
