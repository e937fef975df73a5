#pragma once
// Why: a second run into the same --out must not leave the first run's
// snapshots and figures beside its own (a reader cannot tell them apart), and
// must not delete what the user keeps there either. So each command that
// writes a directory lists what it wrote in <dir>/outputs.json; the next
// command into that directory removes, once it has written its own, the files
// of that list it did not write again. Files hvi never listed are not touched.
//
// Contract: OutputDirectory(dir, fixed) creates dir (an InputError if it is a
// file) and checks, before any work, that none of the fixed output names
// (e.g. "summary.json") is taken by a directory. finish() removes the stale
// files and writes outputs.json (the sorted relative paths of every regular
// file modified since construction, the command's outputs). A command that fails or is interrupted
// before finish() leaves the old list in place, so the next finish() still cleans.
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

namespace hvi::io {

class OutputDirectory {
 public:
  OutputDirectory(const std::filesystem::path& dir, std::initializer_list<const char*> fixed = {});
  void finish();
  const std::filesystem::path& path() const { return dir_; }
  // What finish() removed (relative paths), for the command's report.
  const std::vector<std::string>& removed() const { return removed_; }

 private:
  std::filesystem::path dir_;
  std::filesystem::file_time_type start_;
  std::vector<std::string> previous_;
  std::vector<std::string> removed_;
};

}  // namespace hvi::io
