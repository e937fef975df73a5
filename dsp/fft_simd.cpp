#include "dsp/fft_simd.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

namespace hvi::dsp::simd {

namespace {

void magnitude_scalar(const double* z, std::size_t n, double* out) {
  for (std::size_t k = 0; k < n; ++k) out[k] = std::hypot(z[2 * k], z[2 * k + 1]);
}

void interpolate_scalar(const double* z, std::size_t d, const double* w, std::size_t n,
                        double* out) {
  const double* w0 = w;
  const double* w1 = w + d;
  const double* w2 = w + 2 * d;
  const double* w3 = w + 3 * d;
  for (std::size_t j = 0, base = 0; base < n; ++j, base += d) {
    const double* p = z + 2 * j;  // z_j
    const double ar = p[-2], ai = p[-1], br = p[0], bi = p[1];
    const double cr = p[2], ci = p[3], dr = p[4], di = p[5];
    const std::size_t cnt = std::min(d, n - base);
    for (std::size_t r = 0; r < cnt; ++r) {
      const double re = w0[r] * ar + w1[r] * br + w2[r] * cr + w3[r] * dr;
      const double im = w0[r] * ai + w1[r] * bi + w2[r] * ci + w3[r] * di;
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

// d = 2: even outputs are the samples, odd ones the midpoints
// (-z_{j-1} + 9 z_j + 9 z_{j+1} - z_{j+2}) / 16; two j per step.
__attribute__((target("avx2,fma"))) void interpolate2_avx2(const double* z, std::size_t n,
                                                           double* out) {
  const __m256d c9 = _mm256_set1_pd(9.0 / 16.0), c1 = _mm256_set1_pd(-1.0 / 16.0);
  std::size_t j = 0;
  for (; 2 * j + 4 <= n; j += 2) {
    const double* p = z + 2 * j;
    const __m256d zm = _mm256_loadu_pd(p - 2);  // z_{j-1}, z_j
    const __m256d z0 = _mm256_loadu_pd(p);      // z_j, z_{j+1}
    const __m256d z1 = _mm256_loadu_pd(p + 2);  // z_{j+1}, z_{j+2}
    const __m256d z2 = _mm256_loadu_pd(p + 4);  // z_{j+2}, z_{j+3}
    const __m256d mid =
        _mm256_fmadd_pd(c9, _mm256_add_pd(z0, z1), _mm256_mul_pd(c1, _mm256_add_pd(zm, z2)));
    // hadd interleaves |z_j|^2, |mid_j|^2, |z_{j+1}|^2, |mid_{j+1}|^2.
    const __m256d h = _mm256_hadd_pd(_mm256_mul_pd(z0, z0), _mm256_mul_pd(mid, mid));
    _mm256_storeu_pd(out + 2 * j, _mm256_sqrt_pd(h));
  }
  if (2 * j < n) {
    const double w[8] = {0.0, -1.0 / 16.0, 1.0, 9.0 / 16.0, 0.0, 9.0 / 16.0, 0.0, -1.0 / 16.0};
    interpolate_scalar(z + 2 * j, 2, w, n - 2 * j, out + 2 * j);
  }
}

__attribute__((target("avx2,fma"))) void interpolate_avx2(const double* z, std::size_t d,
                                                          const double* w, std::size_t n,
                                                          double* out) {
  if (d == 2) {
    interpolate2_avx2(z, n, out);
    return;
  }
  if (d < 4) {
    interpolate_scalar(z, d, w, n, out);
    return;
  }
  const double* w0 = w;
  const double* w1 = w + d;
  const double* w2 = w + 2 * d;
  const double* w3 = w + 3 * d;
  for (std::size_t j = 0, base = 0; base < n; ++j, base += d) {
    const double* p = z + 2 * j;
    const __m256d ar = _mm256_set1_pd(p[-2]), ai = _mm256_set1_pd(p[-1]);
    const __m256d br = _mm256_set1_pd(p[0]), bi = _mm256_set1_pd(p[1]);
    const __m256d cr = _mm256_set1_pd(p[2]), ci = _mm256_set1_pd(p[3]);
    const __m256d dr = _mm256_set1_pd(p[4]), di = _mm256_set1_pd(p[5]);
    const std::size_t cnt = std::min(d, n - base);
    std::size_t r = 0;
    for (; r + 4 <= cnt; r += 4) {
      const __m256d v0 = _mm256_loadu_pd(w0 + r), v1 = _mm256_loadu_pd(w1 + r);
      const __m256d v2 = _mm256_loadu_pd(w2 + r), v3 = _mm256_loadu_pd(w3 + r);
      __m256d re = _mm256_mul_pd(v0, ar);
      __m256d im = _mm256_mul_pd(v0, ai);
      re = _mm256_fmadd_pd(v1, br, re);
      im = _mm256_fmadd_pd(v1, bi, im);
      re = _mm256_fmadd_pd(v2, cr, re);
      im = _mm256_fmadd_pd(v2, ci, im);
      re = _mm256_fmadd_pd(v3, dr, re);
      im = _mm256_fmadd_pd(v3, di, im);
      const __m256d m2 = _mm256_fmadd_pd(re, re, _mm256_mul_pd(im, im));
      _mm256_storeu_pd(out + base + r, _mm256_sqrt_pd(m2));
    }
    for (; r < cnt; ++r) {
      const double re = w0[r] * p[-2] + w1[r] * p[0] + w2[r] * p[2] + w3[r] * p[4];
      const double im = w0[r] * p[-1] + w1[r] * p[1] + w2[r] * p[3] + w3[r] * p[5];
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
