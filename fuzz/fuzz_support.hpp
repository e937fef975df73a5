#pragma once
// libFuzzer targets for every reader (issue 10): the bytes go to a file (the
// readers take paths, as the command does) and the reader must either return
// or throw hvi::InputError; anything else (a crash, a sanitizer report, a hang,
// another exception) is a finding. Build: scripts/fuzz.sh.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"

namespace hvi::fuzz {

// One scratch file per process and extension, rewritten for every input.
inline std::filesystem::path scratch(const uint8_t* data, size_t size, const char* ext) {
  const auto path =
      std::filesystem::temp_directory_path() / ("hvi-fuzz-" + std::to_string(::getpid()) + ext);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

template <class Read>
int run(const uint8_t* data, size_t size, const char* ext, Read&& read) {
  const auto path = scratch(data, size, ext);
  try {
    read(path);
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace hvi::fuzz
