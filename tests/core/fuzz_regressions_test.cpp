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

// The kept inputs of traces_h5 crashed, hung or exhausted libhdf5 until a
// check in core/io.cpp caught them first: they must be refused by that check,
// not by the child process dying (which contains every libhdf5 failure, e.g.
// those of hdf5_library/ that no check of ours can see coming).
bool caught_by_a_check(const std::string& message) {
  return message.find("the parser failed") == std::string::npos;
}

TEST(FuzzRegressions, KeptInputsAreRejectedCleanly) {
  const std::map<std::string, std::function<void(const fs::path&)>> readers{
      {"sensors", [](const fs::path& p) { hvi::io::read_sensors(p); }},
      {"arrivals", [](const fs::path& p) { hvi::io::read_arrivals(p); }},
      {"traces_csv", [](const fs::path& p) { hvi::io::read_traces_csv(p); }},
      {"traces_h5", [](const fs::path& p) { hvi::io::read_traces_h5(p); }},
      {"hdf5_library", [](const fs::path& p) { hvi::io::read_traces_h5(p); }},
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
        if (dir.path().filename() == "traces_h5") {
          EXPECT_TRUE(caught_by_a_check(e.what())) << e.what();
        }
      }
    }
  }
  EXPECT_GE(files, 3);
}

}  // namespace
