#pragma once
// Inner loops of the Morlet scalogram that dominate its cost once the FFTs
// are band-limited: the modulus of a complex row, and the 6-point Lagrange
// upsampling of a decimated complex row followed by the modulus. They are
// written with AVX2/FMA intrinsics (selected at run time when the CPU has
// them) because the build targets baseline x86-64 and, with errno-setting
// sqrt, the compiler will not vectorise them on its own. Results equal the
// scalar fallback up to floating-point rounding (FMA contraction).
#include <cstddef>
#include <vector>

namespace hvi::dsp::simd {

// Interpolation stencil: nodes -2, -1, 0, 1, 2, 3 around each decimated sample.
inline constexpr std::size_t kTaps = 6;
inline constexpr std::size_t kLead = 2;  // nodes before the sample

// 6-point Lagrange weights at t = r / d, r = 0..d-1; layout w[m * d + r] for
// node m - kLead.
std::vector<double> lagrange_weights(std::size_t d);

// out[k] = |z_k| for k < n; z interleaved (re, im).
void magnitude(const double* z, std::size_t n, double* out);

// Upsampling by d >= 2 of a complex sequence z_j given at samples j d:
// out[j d + r] = | sum_m w[m d + r] z_{j+m-kLead} | for j d + r < n. z is
// interleaved (re, im) and must be readable from z_{-kLead} to
// z_{ceil(n/d)+kTaps-kLead-1}.
void interpolate_magnitude(const double* z, std::size_t d, const double* w, std::size_t n,
                           double* out);

}  // namespace hvi::dsp::simd
