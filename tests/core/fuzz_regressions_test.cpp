// Every input the fuzzers found (tests/fuzz-regressions/<reader>/) goes through
// its reader in the default suite too: it must be rejected as bad input (or
// read), never crash or hang (ctest's timeout).
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/material.hpp"

namespace {

namespace fs = std::filesystem;

TEST(FuzzRegressions, KeptInputsAreRejectedCleanly) {
  const std::map<std::string, std::function<void(const fs::path&)>> readers{
      {"sensors", [](const fs::path& p) { hvi::io::read_sensors(p); }},
      {"arrivals", [](const fs::path& p) { hvi::io::read_arrivals(p); }},
      {"traces_csv", [](const fs::path& p) { hvi::io::read_traces_csv(p); }},
      {"traces_h5", [](const fs::path& p) { hvi::io::read_traces_h5(p); }},
      {"material", [](const fs::path& p) { hvi::read_material_file(p); }},
  };
  const fs::path root = fs::path(HVI_SOURCE_DIR) / "tests/fuzz-regressions";
  int files = 0;
  for (const auto& dir : fs::directory_iterator(root)) {
    const auto reader = readers.find(dir.path().filename().string());
    if (reader == readers.end()) continue;  // the other readers replay in their own modules
    for (const auto& f : fs::directory_iterator(dir.path())) {
      ++files;
      try {
        reader->second(f.path());
      } catch (const hvi::InputError& e) {
        EXPECT_NE(std::string(e.what()).find(f.path().string()), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_GE(files, 3);
}

}  // namespace
