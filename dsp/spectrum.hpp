#pragma once
// One-sided Fourier spectra of a uniformly sampled trace.
//
// Why: the paper (section 4.1, Figure 5) characterises HVI-induced waves by
// where their energy sits in frequency (S0 mostly below 1 MHz, A0 below
// 200 kHz with a peak near 30 kHz). That needs amplitude and energy spectra
// whose scaling is known, so numbers from different traces, lengths and
// windows compare.
//
// Maths contract. Input x_j, j = 0..n-1, sampled every dt. With detrend the
// mean is removed first; the window w_j is applied; the product is zero-padded
// to N = max(n, zero_pad_to) and transformed with FFTW (r2c, planned once):
//   X_k = sum_j w_j x_j exp(-2 pi i j k / N),   f_k = k df,   df = 1 / (N dt),
//   k = 0 .. N/2 (one-sided; c_k = 1 for k = 0 and, N even, k = N/2; else 2).
// * amplitude_k = c_k |X_k| / sum_j w_j   (coherent gain corrected): a
//   sinusoid A cos(2 pi f_k t + phi) exactly on a bin reads A; a constant
//   (detrend off) reads its value at k = 0. Between bins the reading drops by
//   the window's scalloping loss (rectangular 0.637, Hann 0.849, Hamming
//   0.818, Blackman 0.883 at half a bin).
// * energy_k = c_k dt^2 |X_k|^2 / U,  U = (1/n) sum_j w_j^2  (power gain),
//   an energy spectral density in [unit^2 s / Hz]. For the rectangular window
//   U = 1 and Parseval holds exactly:  sum_k energy_k df = dt sum_j x_j^2
//   (of the detrended x). With a taper, sum_k energy_k df = dt sum_j (w_j x_j)^2 / U:
//   the energy of a stationary (noise-like) signal is preserved on average,
//   but a transient is weighted by w^2/U at its time (Hann: up to 2.67x at
//   the centre, ~0 at the ends). Ratios such as energy_fraction_below() are
//   insensitive to U; use the rectangular window (or a Tukey window with a
//   small alpha, whose U is near 1) when absolute transient energy matters.
// Windows are the symmetric forms on x_j = (j+1)/(n+1) (no zero end points,
// so even n = 1 is well defined): Hann 0.5 - 0.5 cos(2 pi x), Hamming
// 0.54 - 0.46 cos(2 pi x), Blackman 0.42 - 0.5 cos(2 pi x) + 0.08 cos(4 pi x),
// Tukey(alpha): cosine tapers over a fraction alpha of the record, flat
// between (alpha = 0 rectangular, alpha = 1 Hann).
// Non-finite samples (NaN, Inf) are rejected with hvi::InputError.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace hvi::dsp {

enum class Window { rectangular, hann, hamming, blackman, tukey };

struct SpectrumOptions {
  Window window = Window::hann;
  double tukey_alpha = 0.1;     // in [0, 1]; used by Window::tukey only
  std::size_t zero_pad_to = 0;  // FFT length N; 0 = n; otherwise must be >= n
  bool detrend = true;          // remove the mean before windowing
};

struct Spectrum {
  std::vector<double> f_hz;       // k df, k = 0 .. N/2
  std::vector<double> amplitude;  // one-sided amplitude [unit] (see header)
  std::vector<double> energy;     // one-sided energy spectral density [unit^2 s / Hz]
  double df_hz = 0.0;
};

// The window values w_j for n samples (exposed for tests and plots).
std::vector<double> window_values(std::size_t n, Window window, double tukey_alpha = 0.1);

// Spectra of many traces of one length and time step: the FFTW plan and the
// window are made once. compute() is const and thread-safe (each call uses
// its own work arrays).
class SpectrumAnalyzer {
 public:
  // n >= 1 samples, dt_s > 0. Throws InputError on bad arguments.
  explicit SpectrumAnalyzer(std::size_t n, double dt_s, SpectrumOptions options = {});
  ~SpectrumAnalyzer();
  SpectrumAnalyzer(SpectrumAnalyzer&&) noexcept;
  SpectrumAnalyzer& operator=(SpectrumAnalyzer&&) noexcept;

  // x.size() must equal n; non-finite samples throw InputError.
  Spectrum compute(std::span<const double> x) const;

  std::size_t samples() const;
  std::size_t fft_length() const;
  double dt_s() const;
  const SpectrumOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-off convenience: SpectrumAnalyzer(x.size(), dt_s, options).compute(x).
Spectrum spectrum(std::span<const double> x, double dt_s, const SpectrumOptions& options = {});

// Frequency of the largest amplitude at f >= f_min_hz, refined by a parabola
// through the logarithms of the three amplitudes around the peak bin (exact
// for a Gaussian peak; for the Hann window the error is below 0.02 bin, see
// tests). Returns NaN if the spectrum is empty or all zero at f >= f_min_hz.
double peak_frequency_hz(const Spectrum& s, double f_min_hz = 0.0);

// Fraction of the total one-sided energy in bins with f_k < f_hz, in [0, 1].
// Returns NaN if the total energy is zero.
double energy_fraction_below(const Spectrum& s, double f_hz);

}  // namespace hvi::dsp
