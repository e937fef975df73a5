#pragma once
// A one-line progress report with ETA, redrawn on a terminal (stderr) and
// silent otherwise, so logs and CI stay clean.
#include <chrono>
#include <string>

namespace hvi {

class Progress {
 public:
  explicit Progress(std::string label, bool enabled = true);
  ~Progress();
  // fraction in [0, 1]; redraws at most a few times a second.
  void update(double fraction, const std::string& detail = {});
  void finish();

 private:
  std::string label_;
  bool active_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace hvi
