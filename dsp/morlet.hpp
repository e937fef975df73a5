#pragma once
// Morlet scalogram: the modulus of a continuous wavelet transform computed
// with FFTs.
//
// Why: HVI signals are dispersive multi-mode packets (paper Figure 6); a
// time-frequency map with the Rayleigh-Lamb group-velocity curves on top shows
// which modes arrive when. The map has to be cheap (every trace of every run)
// and its numbers meaningful, hence an amplitude normalisation and an explicit
// edge (cone-of-influence) mask.
//
// Maths contract. Input x_j, j = 0..n-1, step dt. For each analysis frequency
// f_c (log- or linearly spaced in [f_min, f_max], ascending, row i_f = 0 is
// f_min) the transform is the analytic band-pass
//   W(f_c, t) = integral X(f) G(f; f_c) exp(2 pi i f t) df,
//   G(f; f_c) = 2 exp(-(f - f_c)^2 / (2 sigma_f^2))  for f > 0, 0 for f <= 0,
//   sigma_f = f_c / omega0,
// i.e. the analytic Morlet wavelet of scale s = omega0 / (2 pi f_c) (time
// envelope exp(-t^2 / (2 s^2)), centre angular frequency omega0 / s), with
// amplitude (L1-type) normalisation: the filter gain is 2 at f_c, so
// A cos(2 pi f_c t + phi) reads magnitude A at frequency f_c (away from the
// edges), for every f_c. magnitude = |W|. The scale-frequency relation is the
// filter's peak (f_c = omega0 / (2 pi s)), which is also where a tone's ridge
// lies for this normalisation.
// Admissibility: the Morlet correction term (the wavelet's mean) is
// exp(-omega0^2 / 2) relative (1.5e-8 for omega0 = 6); it is neglected, and
// omega0 < 5 is refused. The DC bin gets zero weight (analytic filter), so a
// constant signal reads ~0 away from the edges.
// Frequencies above ~0.55 of Nyquist see their filter truncated at Nyquist;
// f_max must not exceed Nyquist.
//
// Edges: x is zero-padded to an FFT length N >= n + P with
// P = (kappa - sqrt 2) s_max / dt, kappa = sqrt(2 ln(10 / accuracy)), so that
// at every reliable sample (>= sqrt(2) s from both ends, see below) the
// circular wrap-around weighs below accuracy/10; s_max is capped at
// n dt / (2 sqrt 2), beyond which a row has no reliable sample. The cone of
// influence at f_c has half-width ceil(sqrt(2) s / dt) samples at each end
// (the e-folding time of the wavelet power, Torrence & Compo 1998): a step or
// spike at the edge has decayed by e^-2 in power there. Samples outside
// [coi_begin, coi_end) are edge-affected.
//
// Fast path (band_limited = true, the default). W(f_c, .) is band-limited to
// f_c +- kappa sigma_f. Per frequency the band is shifted to baseband,
// inverse-transformed at length M = N / D (D a power of two, the largest that
// keeps the baseband signal oversampled so that 6-point Lagrange
// interpolation meets `accuracy`), and the complex signal is interpolated
// back to every sample; the modulus is unaffected by the shift. Error:
// max |fast - reference| <= ~accuracy x (amplitude of the signal in the
// band), measured in tests/dsp/morlet_test.cpp and docs/scalogram.md.
// band_limited = false is the reference: one full-length inverse FFT per
// frequency, no truncation.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace hvi::dsp {

struct MorletOptions {
  double f_min_hz = 0.0;  // > 0
  double f_max_hz = 0.0;  // >= f_min_hz, <= Nyquist
  std::size_t n_freq = 300;
  bool log_spacing = true;
  // Non-dimensional centre frequency omega0 = 2 pi f_c s (>= 5). The
  // wavelet's time standard deviation is omega0 / (2 pi f_c), i.e. omega0 / pi
  // ~ 1.9 cycles inside +-1 standard deviation for omega0 = 6; its frequency
  // standard deviation is f_c / omega0.
  double omega0 = 6.0;
  // Extensions.
  bool band_limited = true;    // false: full-length reference path
  double accuracy = 1e-4;      // target relative error of the fast path, in [1e-8, 1e-2]
  int threads = 1;             // OpenMP threads over frequencies; 0 = OpenMP default
  bool measure_plans = false;  // FFTW_MEASURE: slower set-up (~1 s), faster compute
};

struct Scalogram {
  std::vector<double> f_hz;  // ascending
  double t0_s = 0.0;
  double dt_s = 0.0;
  std::size_t n_time = 0;
  std::vector<double> magnitude;  // row-major n_freq x n_time, magnitude[i_f * n_time + k]
  // Per frequency: samples outside [coi_begin, coi_end) are inside the cone
  // of influence (edge-affected). coi_begin <= coi_end.
  std::vector<std::size_t> coi_begin, coi_end;

  std::size_t n_freq() const { return f_hz.size(); }
  double time_s(std::size_t k) const { return t0_s + static_cast<double>(k) * dt_s; }
  double at(std::size_t i_f, std::size_t k) const { return magnitude[i_f * n_time + k]; }
  bool reliable(std::size_t i_f, std::size_t k) const {
    return k >= coi_begin[i_f] && k < coi_end[i_f];
  }
};

// The analysis frequencies of `options` (validated as by MorletTransform).
std::vector<double> morlet_frequencies(const MorletOptions& options);

// Plans, filters and work buffers for traces of one length and step.
// compute() reuses them (not const: one object per calling thread); its
// OpenMP threads use per-thread buffers made in the constructor.
class MorletTransform {
 public:
  // Throws InputError on bad options (n_samples >= 1, dt_s > 0, 0 < f_min <=
  // f_max <= Nyquist, n_freq >= 1, omega0 >= 5, accuracy in [1e-8, 1e-2]) and
  // when n_samples x n_freq exceeds 5e8 cells (4 GB of magnitudes).
  MorletTransform(std::size_t n_samples, double dt_s, const MorletOptions& options);
  ~MorletTransform();
  MorletTransform(MorletTransform&&) noexcept;
  MorletTransform& operator=(MorletTransform&&) noexcept;

  // x.size() must equal n_samples; non-finite samples throw InputError.
  Scalogram compute(std::span<const double> x, double t0_s = 0.0);
  // Same, filling `out` (its storage is reused when the sizes match: no
  // allocation or page faults in a loop over traces).
  void compute(std::span<const double> x, Scalogram& out, double t0_s = 0.0);

  std::size_t samples() const;
  std::size_t fft_length() const;  // N
  const std::vector<double>& frequencies_hz() const;
  // Inverse-FFT length used for frequency row i_f (N on the reference path).
  std::size_t row_length(std::size_t i_f) const;
  const MorletOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-off convenience: MorletTransform(x.size(), dt_s, options).compute(x).
Scalogram scalogram(std::span<const double> x, double dt_s, const MorletOptions& options);

}  // namespace hvi::dsp
