#pragma once
// Inner loops of the Morlet scalogram that dominate its cost once the FFTs
// are band-limited: the modulus of a complex row and the 4-point Lagrange
// upsampling of a decimated complex row followed by the modulus. They are
// written with AVX2/FMA intrinsics (selected at run time when the CPU has
// them) because the build targets baseline x86-64 and, with errno-setting
// sqrt, the compiler will not vectorise them on its own. Results equal the
// scalar fallback up to floating-point rounding (FMA contraction).
#include <cstddef>

namespace hvi::dsp::simd {

// out[k] = |z_k| for k < n; z interleaved (re, im).
void magnitude(const double* z, std::size_t n, double* out);

// Upsampling by d (a power of two >= 2) of a complex sequence z_j given at
// samples j d: out[j d + r] = | sum_{m=-1..2} w[(m+1) d + r] z_{j+m} | for
// j d + r < n. z is interleaved (re, im) and must be readable from z_{-1} to
// z_{ceil(n/d)+1}.
void interpolate_magnitude(const double* z, std::size_t d, const double* w, std::size_t n,
                           double* out);

}  // namespace hvi::dsp::simd
