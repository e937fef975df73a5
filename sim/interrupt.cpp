#include "sim/interrupt.hpp"

#include <csignal>

namespace hvi::sim {

namespace {

std::atomic<bool> g_interrupt{false};  // set by the signal handler only
std::atomic<int> g_signal{0};
std::atomic<int> g_guards{0};
void on_signal(int sig) {
  if (g_interrupt.load()) std::signal(sig, SIG_DFL);  // a second ^C kills
  g_signal.store(sig);
  g_interrupt.store(true);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  if (g_guards.fetch_add(1) == 0) {
    g_interrupt.store(false);
    g_signal.store(0);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
  }
}
InterruptGuard::~InterruptGuard() {
  if (g_guards.fetch_sub(1) == 1) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  }
}
const std::atomic<bool>* InterruptGuard::flag() const {
  return &g_interrupt;
}
bool InterruptGuard::requested() const {
  return g_interrupt.load();
}
int InterruptGuard::exit_code() const {
  return g_interrupt.load() ? 128 + (g_signal.load() ? g_signal.load() : SIGINT) : 0;
}

}  // namespace hvi::sim
