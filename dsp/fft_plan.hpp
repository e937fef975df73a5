#pragma once
// Thin RAII layer over FFTW for the dsp module (spectra, Morlet scalograms).
//
// Why it exists: FFTW's planner (plan creation and destruction, wisdom) is not
// thread-safe, while fftw_execute* on an existing plan is. Every plan in hvi is
// therefore created and destroyed under one process-wide mutex
// (planner_mutex()), and executed later, possibly from several threads, with
// the new-array interface (fftw_execute_dft(plan, in, out)) on buffers
// allocated by fftw_malloc so that their alignment matches the planning arrays.
//
// Conventions (FFTW's, unnormalised):
//   forward  X_k = sum_j x_j exp(-2 pi i j k / N)
//   backward x_j = sum_k X_k exp(+2 pi i j k / N)   (backward(forward(x)) = N x)
// This header is internal to dsp: public headers do not expose FFTW types.
#include <fftw3.h>

#include <cstddef>
#include <memory>
#include <mutex>

namespace hvi::dsp::fft {

// The one mutex that serialises FFTW planner calls in this process. Modules
// that create FFTW plans themselves should lock it too.
std::mutex& planner_mutex();

struct FftwFree {
  void operator()(void* p) const noexcept { fftw_free(p); }
};
using RealBuffer = std::unique_ptr<double[], FftwFree>;
using ComplexBuffer = std::unique_ptr<fftw_complex[], FftwFree>;

// SIMD-aligned buffers (fftw_malloc); contents are uninitialised.
RealBuffer alloc_real(std::size_t n);
ComplexBuffer alloc_complex(std::size_t n);

// Owns an fftw_plan; destruction takes the planner mutex.
class Plan {
 public:
  Plan() = default;
  explicit Plan(fftw_plan p) : p_(p) {}
  ~Plan();
  Plan(Plan&& o) noexcept : p_(o.p_) { o.p_ = nullptr; }
  Plan& operator=(Plan&& o) noexcept;
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;
  fftw_plan get() const { return p_; }
  explicit operator bool() const { return p_ != nullptr; }

 private:
  fftw_plan p_ = nullptr;
};

// Planner effort: estimate plans in microseconds; measure plans in ~0.1-0.5 s
// per size and executes ~1.5-2x faster for repeated transforms.
enum class Effort { estimate, measure };

// Real-to-complex forward transform of length n (n/2+1 outputs). With
// Effort::measure the arrays are overwritten while planning.
Plan plan_r2c(std::size_t n, double* in, fftw_complex* out, Effort effort);
// Complex backward (exp(+i...)) transform of length n, out of place.
Plan plan_c2c_backward(std::size_t n, fftw_complex* in, fftw_complex* out, Effort effort);

// Smallest m >= n_min with m = 2^a 3^b 5^c 7^d (fast FFTW sizes) that is a
// multiple of `multiple_of` (which must itself be 7-smooth, e.g. a power of 2).
std::size_t good_size(std::size_t n_min, std::size_t multiple_of = 1);

}  // namespace hvi::dsp::fft
