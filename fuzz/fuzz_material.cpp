#include "core/material.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hvi::fuzz::run(data, size, ".toml", [](const auto& p) { hvi::read_material_file(p); });
}
