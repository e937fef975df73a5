#pragma once
// Process CPU time for the run's timing figures (summary.json timing_s).
//
// Why process time: the solvers run OpenMP threads, so the figure that adds up
// across components (and matches cpu_s) is the CPU time of all threads,
// CLOCK_PROCESS_CPUTIME_ID, not the calling thread's or the wall clock.
#include <time.h>

namespace hvi {

// Process CPU time (all threads), s.
inline double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Adds the CPU time of its scope to a counter.
class CpuScope {
 public:
  explicit CpuScope(double& acc) : acc_(acc), t0_(cpu_now()) {}
  ~CpuScope() { acc_ += cpu_now() - t0_; }
  CpuScope(const CpuScope&) = delete;
  CpuScope& operator=(const CpuScope&) = delete;

 private:
  double& acc_;
  double t0_;
};

}  // namespace hvi
