#pragma once
// A one-line progress report with ETA on stderr: redrawn in place on a
// terminal; in a log (stderr not a terminal) one plain line every 10 s, so a
// long run is visibly alive without flooding the log, and nothing at all for
// work done in under 10 s.
#include <chrono>
#include <string>

namespace hvi {

class Progress {
 public:
  explicit Progress(std::string label, bool enabled = true,
                    std::chrono::milliseconds log_interval = std::chrono::seconds(10));
  ~Progress();
  // fraction in [0, 1]; redraws at most a few times a second.
  void update(double fraction, const std::string& detail = {});
  void finish();

 private:
  std::string label_;
  bool active_;
  bool terminal_;
  bool logged_ = false;  // a log line was written
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::milliseconds log_interval_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace hvi
