// OutputDirectory (core/output_dir.hpp): a second command into the same
// directory removes what the first wrote and it did not, keeps the user's
// files, and refuses an output name taken by a directory before any work.
#include "core/output_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace {

namespace fs = std::filesystem;

class OutputDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hvi_output_dir_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(OutputDir, ASecondRunRemovesTheFirstRunsStaleOutputsOnly) {
  {
    hvi::io::OutputDirectory out(dir_, {"summary.json"});
    hvi::io::ensure_directory(dir_ / "snapshots");
    hvi::io::write_text(dir_ / "summary.json", "{}");
    hvi::io::write_text(dir_ / "s1_spectrum.png", "old");
    hvi::io::write_text(dir_ / "snapshots" / "particles_00007.h5", "old");
    out.finish();
    EXPECT_TRUE(out.removed().empty());
  }
  std::ofstream(dir_ / "notes.txt") << "the user's";
  std::this_thread::sleep_for(std::chrono::milliseconds(120));  // past the clock margin
  hvi::io::OutputDirectory again(dir_, {"summary.json"});
  hvi::io::write_text(dir_ / "summary.json", "{}");
  hvi::io::write_text(dir_ / "s2_spectrum.png", "new");
  again.finish();
  EXPECT_TRUE(fs::exists(dir_ / "summary.json"));
  EXPECT_TRUE(fs::exists(dir_ / "s2_spectrum.png"));
  EXPECT_FALSE(fs::exists(dir_ / "s1_spectrum.png"));
  EXPECT_FALSE(fs::exists(dir_ / "snapshots"));  // emptied, so removed
  EXPECT_TRUE(fs::exists(dir_ / "notes.txt"));   // never listed: never touched
  EXPECT_EQ(again.removed().size(), 2u);
}

TEST_F(OutputDir, ListedPathsStayInsideTheDirectoryAndADamagedListRemovesNothing) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "keep.csv") << "x";
  std::ofstream(dir_.parent_path() / "hvi_output_dir_outside.txt") << "x";
  std::ofstream(dir_ / "outputs.json")
      << R"({"files": ["keep.csv", "../hvi_output_dir_outside.txt", "/etc/passwd", 3]})";
  {
    std::this_thread::sleep_for(std::chrono::milliseconds(120));
    hvi::io::OutputDirectory out(dir_);
    out.finish();
  }
  EXPECT_FALSE(fs::exists(dir_ / "keep.csv"));  // listed, inside, not rewritten: stale
  EXPECT_TRUE(fs::exists(dir_.parent_path() / "hvi_output_dir_outside.txt"));
  fs::remove(dir_.parent_path() / "hvi_output_dir_outside.txt");
  std::ofstream(dir_ / "outputs.json") << "{ not json";
  std::ofstream(dir_ / "other.csv") << "x";
  hvi::io::OutputDirectory out(dir_);
  out.finish();
  EXPECT_TRUE(fs::exists(dir_ / "other.csv"));
}

TEST_F(OutputDir, AnOutputNameTakenByADirectoryIsRefusedBeforeWork) {
  fs::create_directories(dir_ / "summary.json");
  EXPECT_THROW(hvi::io::OutputDirectory(dir_, {"summary.json", "gauges.h5"}), hvi::InputError);
  fs::remove_all(dir_);
  std::ofstream(dir_) << "a file";
  EXPECT_THROW(hvi::io::OutputDirectory(dir_, {}), hvi::InputError);
  fs::remove(dir_);
}

}  // namespace
