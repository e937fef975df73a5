#include "dsp/fft_plan.hpp"

#include <climits>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

namespace hvi::dsp::fft {

std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

namespace {

int checked_int(std::size_t n) {
  if (n == 0 || n > static_cast<std::size_t>(INT_MAX))
    throw std::length_error("FFT length " + std::to_string(n) + " out of FFTW's range");
  return static_cast<int>(n);
}

unsigned flags_of(Effort e) {
  return e == Effort::measure ? FFTW_MEASURE : FFTW_ESTIMATE;
}

}  // namespace

RealBuffer alloc_real(std::size_t n) {
  auto* p = fftw_alloc_real(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return RealBuffer(p);
}

ComplexBuffer alloc_complex(std::size_t n) {
  auto* p = fftw_alloc_complex(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return ComplexBuffer(p);
}

Plan::~Plan() {
  if (p_ != nullptr) {
    std::lock_guard<std::mutex> lock(planner_mutex());
    fftw_destroy_plan(p_);
  }
}

Plan& Plan::operator=(Plan&& o) noexcept {
  if (this != &o) {
    Plan old(p_);  // destroyed (under the mutex) at the end of this scope
    p_ = o.p_;
    o.p_ = nullptr;
  }
  return *this;
}

Plan plan_r2c(std::size_t n, double* in, fftw_complex* out, Effort effort) {
  const int ni = checked_int(n);
  fftw_plan p;
  {
    std::lock_guard<std::mutex> lock(planner_mutex());
    p = fftw_plan_dft_r2c_1d(ni, in, out, flags_of(effort));
  }
  if (p == nullptr)
    throw std::runtime_error("FFTW could not plan an r2c transform of " + std::to_string(n));
  return Plan(p);
}

Plan plan_c2c_backward(std::size_t n, fftw_complex* in, fftw_complex* out, Effort effort) {
  const int ni = checked_int(n);
  fftw_plan p;
  {
    std::lock_guard<std::mutex> lock(planner_mutex());
    p = fftw_plan_dft_1d(ni, in, out, FFTW_BACKWARD, flags_of(effort));
  }
  if (p == nullptr)
    throw std::runtime_error("FFTW could not plan a c2c transform of " + std::to_string(n));
  return Plan(p);
}

std::size_t good_size(std::size_t n_min, std::size_t multiple_of) {
  if (multiple_of == 0) multiple_of = 1;
  const std::size_t base =
      (n_min + multiple_of - 1) / multiple_of;  // need base * multiple_of >= n_min
  const std::size_t limit = std::numeric_limits<std::size_t>::max() / 8;
  std::size_t best = std::numeric_limits<std::size_t>::max();
  // Enumerate 7-smooth numbers m >= base; the best is below 2 * base.
  const std::size_t target = base < 1 ? 1 : base;
  for (std::size_t a = 1; a < limit; a *= 2) {
    for (std::size_t b = a; b < limit; b *= 3) {
      for (std::size_t c = b; c < limit; c *= 5) {
        for (std::size_t d = c; d < limit; d *= 7) {
          if (d >= target) {
            if (d < best) best = d;
            break;
          }
        }
        if (c >= target) break;
      }
      if (b >= target) break;
    }
    if (a >= target) break;
  }
  return best * multiple_of;
}

}  // namespace hvi::dsp::fft
