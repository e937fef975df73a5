#pragma once
// Ctrl-C during a simulation: the run stops between steps and writes what it
// has (interrupted: true) instead of dying with nothing on disk. Why a guard
// object: the signal handler may only set a flag, and the default action must
// come back when the command ends (a second ^C still kills a stuck writer).
//
// Contract: while a guard is alive, SIGINT and SIGTERM set flag(); the first
// guard installs the handlers and the last one restores them. The flag is
// process-wide state (a signal handler has no other place to write).
#include <atomic>

namespace hvi::sim {

// While alive, SIGINT (and SIGTERM) set stop() instead of killing the process;
// a second SIGINT restores the default action. One guard at a time.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  const std::atomic<bool>* flag() const;
  bool requested() const;
  // 128 + the signal that asked to stop (130 for SIGINT, 143 for SIGTERM), 0 if none.
  int exit_code() const;
};

}  // namespace hvi::sim
