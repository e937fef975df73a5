#include "dsp/fft_simd.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

namespace hvi::dsp::simd {

std::vector<double> lagrange_weights(std::size_t d) {
  std::vector<double> w(kTaps * d);
  for (std::size_t r = 0; r < d; ++r) {
    const double t = static_cast<double>(r) / static_cast<double>(d);
    for (std::size_t m = 0; m < kTaps; ++m) {
      const double xm = static_cast<double>(m) - static_cast<double>(kLead);
      double num = 1.0, den = 1.0;
      for (std::size_t q = 0; q < kTaps; ++q) {
        if (q == m) continue;
        const double xq = static_cast<double>(q) - static_cast<double>(kLead);
        num *= t - xq;
        den *= xm - xq;
      }
      w[m * d + r] = num / den;
    }
  }
  return w;
}

namespace {

void magnitude_scalar(const double* z, std::size_t n, double* out) {
  for (std::size_t k = 0; k < n; ++k) out[k] = std::hypot(z[2 * k], z[2 * k + 1]);
}

void interpolate_scalar(const double* z, std::size_t d, const double* w, std::size_t n,
                        double* out) {
  for (std::size_t j = 0, base = 0; base < n; ++j, base += d) {
    const double* p = z + 2 * j - 2 * kLead;  // z_{j-kLead}
    const std::size_t cnt = std::min(d, n - base);
    for (std::size_t r = 0; r < cnt; ++r) {
      double re = 0.0, im = 0.0;
      for (std::size_t m = 0; m < kTaps; ++m) {
        re += w[m * d + r] * p[2 * m];
        im += w[m * d + r] * p[2 * m + 1];
      }
      out[base + r] = std::sqrt(re * re + im * im);
    }
  }
}

__attribute__((target("avx2,fma"))) void magnitude_avx2(const double* z, std::size_t n,
                                                        double* out) {
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    const __m256d a = _mm256_loadu_pd(z + 2 * k);                                // r0 i0 r1 i1
    const __m256d b = _mm256_loadu_pd(z + 2 * k + 4);                            // r2 i2 r3 i3
    const __m256d h = _mm256_hadd_pd(_mm256_mul_pd(a, a), _mm256_mul_pd(b, b));  // 0 2 1 3
    const __m256d m = _mm256_permute4x64_pd(h, 0xD8);                            // 0 1 2 3
    _mm256_storeu_pd(out + k, _mm256_sqrt_pd(m));
  }
  for (; k < n; ++k) out[k] = std::sqrt(z[2 * k] * z[2 * k] + z[2 * k + 1] * z[2 * k + 1]);
}

// d = 2: even outputs are the samples, odd ones the Lagrange midpoints
// (3 z_{j-2} - 25 z_{j-1} + 150 z_j + 150 z_{j+1} - 25 z_{j+2} + 3 z_{j+3}) / 256;
// two j per step.
__attribute__((target("avx2,fma"))) void interpolate2_avx2(const double* z, std::size_t n,
                                                           const double* w, double* out) {
  const __m256d c0 = _mm256_set1_pd(150.0 / 256.0), c1 = _mm256_set1_pd(-25.0 / 256.0);
  const __m256d c2 = _mm256_set1_pd(3.0 / 256.0);
  std::size_t j = 0;
  for (; 2 * j + 4 <= n; j += 2) {
    const double* p = z + 2 * j;
    // Each register holds two consecutive complex samples (for j and j+1).
    const __m256d zm2 = _mm256_loadu_pd(p - 4), zm1 = _mm256_loadu_pd(p - 2);
    const __m256d z0 = _mm256_loadu_pd(p), z1 = _mm256_loadu_pd(p + 2);
    const __m256d z2 = _mm256_loadu_pd(p + 4), z3 = _mm256_loadu_pd(p + 6);
    __m256d mid = _mm256_mul_pd(c0, _mm256_add_pd(z0, z1));
    mid = _mm256_fmadd_pd(c1, _mm256_add_pd(zm1, z2), mid);
    mid = _mm256_fmadd_pd(c2, _mm256_add_pd(zm2, z3), mid);
    // hadd interleaves |z_j|^2, |mid_j|^2, |z_{j+1}|^2, |mid_{j+1}|^2.
    const __m256d h = _mm256_hadd_pd(_mm256_mul_pd(z0, z0), _mm256_mul_pd(mid, mid));
    _mm256_storeu_pd(out + 2 * j, _mm256_sqrt_pd(h));
  }
  if (2 * j < n) interpolate_scalar(z + 2 * j, 2, w, n - 2 * j, out + 2 * j);
}

__attribute__((target("avx2,fma"))) void interpolate_avx2(const double* z, std::size_t d,
                                                          const double* w, std::size_t n,
                                                          double* out) {
  if (d == 2) {
    interpolate2_avx2(z, n, w, out);
    return;
  }
  if (d < 4) {
    interpolate_scalar(z, d, w, n, out);
    return;
  }
  for (std::size_t j = 0, base = 0; base < n; ++j, base += d) {
    const double* p = z + 2 * j - 2 * kLead;
    __m256d zr[kTaps], zi[kTaps];
    for (std::size_t m = 0; m < kTaps; ++m) {
      zr[m] = _mm256_set1_pd(p[2 * m]);
      zi[m] = _mm256_set1_pd(p[2 * m + 1]);
    }
    const std::size_t cnt = std::min(d, n - base);
    std::size_t r = 0;
    for (; r + 4 <= cnt; r += 4) {
      __m256d v = _mm256_loadu_pd(w + r);
      __m256d re = _mm256_mul_pd(v, zr[0]);
      __m256d im = _mm256_mul_pd(v, zi[0]);
      for (std::size_t m = 1; m < kTaps; ++m) {
        v = _mm256_loadu_pd(w + m * d + r);
        re = _mm256_fmadd_pd(v, zr[m], re);
        im = _mm256_fmadd_pd(v, zi[m], im);
      }
      const __m256d m2 = _mm256_fmadd_pd(re, re, _mm256_mul_pd(im, im));
      _mm256_storeu_pd(out + base + r, _mm256_sqrt_pd(m2));
    }
    for (; r < cnt; ++r) {
      double re = 0.0, im = 0.0;
      for (std::size_t m = 0; m < kTaps; ++m) {
        re += w[m * d + r] * p[2 * m];
        im += w[m * d + r] * p[2 * m + 1];
      }
      out[base + r] = std::sqrt(re * re + im * im);
    }
  }
}

bool have_avx2() {
  static const bool ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return ok;
}

}  // namespace

void magnitude(const double* z, std::size_t n, double* out) {
  if (have_avx2())
    magnitude_avx2(z, n, out);
  else
    magnitude_scalar(z, n, out);
}

void interpolate_magnitude(const double* z, std::size_t d, const double* w, std::size_t n,
                           double* out) {
  if (have_avx2())
    interpolate_avx2(z, d, w, n, out);
  else
    interpolate_scalar(z, d, w, n, out);
}

}  // namespace hvi::dsp::simd
