#pragma once
// Running the hvi command from a test: exit code and stderr, a scratch
// directory per test, and the bad-input contract (exit 2, one line).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <vector>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

extern char** environ;

namespace hvi::test {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string err;
};

inline Result run(const std::string& args) {
  // One file per process: ctest runs the tests of this file side by side.
  const fs::path err =
      fs::temp_directory_path() / ("hvi_cli_test." + std::to_string(::getpid()) + ".err");
  const std::string cmd = std::string(HVI_EXE) + " " + args + " >/dev/null 2>" + err.string();
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  in.close();
  fs::remove(err);
  return r;
}

// Starts `args` (args[0] the program), sends SIGINT once `ready` exists (or after 30 s), and
// returns the exit code (-1 when it did not exit normally or could not start).
inline int interrupt_when(std::vector<std::string> args, const fs::path& ready) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  for (int k = 0; k < 600 && !fs::exists(ready); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(pid, SIGINT);
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

// A file's bytes (empty when it cannot be read).
inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::string data(const std::string& rel) {
  return std::string(HVI_DATA_DIR) + "/" + rel;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("hvi_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  // Bad input: exit 2, exactly one line on stderr starting "hvi: error: ".
  void expect_bad_input(const std::string& args, const std::string& fragment) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("hvi: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  }
  fs::path dir_;
};

}  // namespace hvi::test
