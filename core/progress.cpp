#include "core/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include <fmt/core.h>

namespace hvi {

namespace {
std::string format_seconds(double s) {
  if (s < 0 || s > 1e7) return "--";
  const auto total = static_cast<long>(s + 0.5);
  if (total >= 3600) return fmt::format("{}h{:02}m", total / 3600, (total / 60) % 60);
  if (total >= 60) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}s", total);
}
}  // namespace

Progress::Progress(std::string label, bool enabled, std::chrono::milliseconds log_interval)
    : label_(std::move(label)),
      active_(enabled),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      log_interval_(log_interval),
      last_draw_(terminal_ ? start_ - std::chrono::seconds(1) : start_) {}

Progress::~Progress() {
  finish();
}

void Progress::update(double fraction, const std::string& detail) {
  if (!active_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < (terminal_ ? std::chrono::milliseconds(250) : log_interval_)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = fraction > 1e-6 ? elapsed * (1.0 - fraction) / fraction : -1.0;
  if (terminal_) {
    fmt::print(stderr, "\r{}: {:5.1f}%  elapsed {}  ETA {}  {}\x1b[K", label_, 100.0 * fraction,
               format_seconds(elapsed), format_seconds(eta), detail);
  } else {
    fmt::print(stderr, "{}: {:5.1f}%  elapsed {}  ETA {}  {}\n", label_, 100.0 * fraction,
               format_seconds(elapsed), format_seconds(eta), detail);
    logged_ = true;
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (!active_ || finished_) return;
  finished_ = true;
  if (terminal_) {
    fmt::print(stderr, "\n");
  } else if (logged_) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    fmt::print(stderr, "{}: done in {}\n", label_, format_seconds(elapsed));
  }
}

}  // namespace hvi
