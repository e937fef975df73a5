#pragma once
// Synthetic guided-wave records with a known first arrival.
//
// Why: pickers, mode splitting and location can only be verified against a
// signal whose true onset is known exactly. Real HVI records are dispersive S0
// followed by a slower, larger, strongly dispersive A0 (paper, section 3); this
// module builds that from first principles so tests, benchmarks and the bundled
// example data share one definition of "the true arrival".
//
// Maths contract
//   Each mode m in {S0, A0} is a source pulse p_m(t) propagated over a distance r
//   in the frequency domain:
//       X_m(f) = A_m * g(r) * H(f) * P_m(f) * exp(-i 2 pi f r / c_m(f)),
//   where P_m is the DFT of the pulse, c_m(f) the phase velocity (any callable,
//   e.g. the Rayleigh-Lamb curves of dsp/dispersion.hpp, or the closed forms
//   below), g(r) = sqrt(r_ref / r) the cylindrical spreading (or 1), and H(f) a
//   raised-cosine high-pass from 0 to highpass_hz (the band of an AE
//   preamplifier; it keeps the near-DC part of A0, whose group velocity tends to
//   zero, from arriving arbitrarily late and wrapping round the periodic DFT).
//   The DFT is zero-padded to at least 4x the record (power of two).
//   Source pulse: a Hann-windowed sine burst of n cycles at f_c starting at
//   start_s, p(t) = sin^2(pi u / T) sin(2 pi f_c u), u = t - start_s in [0, T],
//   T = n / f_c; zero elsewhere (compact support, zero mean for integer n).
//   A_S0 = amplitude, A_A0 = amplitude / s0_to_a0_ratio (ratio of the two source
//   pulse amplitudes; the received ratio also carries the dispersion).
//
//   True first arrival (used by every test): s0_onset_s is the first time at
//   which the envelope |analytic signal| of the noise-free S0 component reaches
//   onset_fraction (default 1%) of its peak, linearly interpolated between
//   samples. It is exact for the generated samples, whatever c_S0(f) is.
//
//   Noise: white Gaussian, std::mt19937_64 seeded with `seed`, of standard
//   deviation sigma = s0_peak / 10^(snr_db / 20), i.e.
//       SNR_dB = 10 log10( max_t s0(t)^2 / sigma^2 )   (peak power of the
//   first-arrival packet over noise power). snr_db = +inf means no noise.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <span>
#include <vector>

namespace hvi::dsp {

// Phase velocity in m/s as a function of frequency in Hz (f >= 0).
using PhaseVelocity = std::function<double(double f_hz)>;

// Closed-form S0: c(f) = c_R + (c_p - c_R) / (1 + beta x^2), x = pi f d / c_p
// (x = k h with h = d/2 at low frequency), beta = a c_p / (c_p - c_R),
// a = nu^2 / (6 (1 - nu)^2); this matches the low-frequency expansion
// c = c_p (1 - a (kh)^2) and tends to the Rayleigh speed at high frequency.
PhaseVelocity closed_form_s0(double plate_speed_m_s, double rayleigh_speed_m_s, double thickness_m,
                             double poisson_ratio);
// Closed-form A0: Kirchhoff flexural c_f = sqrt(omega) (D / rho d)^(1/4) with
// D / (rho d) = c_p^2 d^2 / 12, smoothly capped at the Rayleigh speed:
// c = (c_f^-2 + c_R^-2)^(-1/2).
PhaseVelocity closed_form_a0(double plate_speed_m_s, double rayleigh_speed_m_s, double thickness_m);
// Rayleigh speed from the bulk shear speed and Poisson's ratio (Viktorov's fit,
// c_R = c_T (0.862 + 1.14 nu) / (1 + nu), within 0.5% for 0 < nu < 0.5).
double rayleigh_speed_approx(double shear_speed_m_s, double poisson_ratio);

// Defaults: a 2 mm Al 2024 plate (DESIGN.md: c_p = 5585 m/s, c_T = 3205 m/s, nu = 0.342).
inline constexpr double kAl2024PlateSpeed = 5585.0;
inline constexpr double kAl2024ShearSpeed = 3205.0;
inline constexpr double kAl2024Poisson = 0.342;

struct SourcePulse {
  double centre_hz = 500e3;
  double cycles = 2.0;
  double start_s = 0.0;  // time the pulse leaves the source
  double duration_s() const { return cycles / centre_hz; }
  double operator()(double t_s) const;
};

struct LambSignalOptions {
  double distance_m = 0.1;
  double t0_s = 0.0;  // time of sample 0
  double dt_s = 1e-7;
  std::size_t samples = 1000;
  SourcePulse s0_pulse{300e3, 2.0, 0.0};  // broadband, 0-600 kHz (paper: S0 < 1 MHz)
  SourcePulse a0_pulse{100e3, 2.0, 0.0};
  PhaseVelocity s0_phase;  // empty: closed_form_s0 for 2 mm Al 2024
  PhaseVelocity a0_phase;  // empty: closed_form_a0 for 2 mm Al 2024
  double amplitude = 1.0;
  double s0_to_a0_ratio = 0.5;  // source S0 / A0 amplitude (< 1: A0 larger, as in HVI)
  bool geometric_spreading = true;
  double reference_distance_m = 0.1;  // g(r_ref) = 1
  double highpass_hz = 10e3;
  double onset_fraction = 0.01;
  double snr_db = std::numeric_limits<double>::infinity();
  std::uint64_t seed = 1;
};

struct LambSignal {
  std::vector<double> s0;     // noise-free S0 component
  std::vector<double> a0;     // noise-free A0 component
  std::vector<double> noisy;  // s0 + a0 + noise (one face)
  double s0_onset_s = 0.0;    // true first arrival (see contract); NaN if S0 is empty
  double s0_peak = 0.0;       // max |s0|
  double noise_rms = 0.0;     // sigma of the noise added to `noisy`
};

// InputError for non-positive dt, distance, frequencies or speeds, zero samples.
LambSignal synthesize_lamb(const LambSignalOptions& options);

// sigma = peak / 10^(snr_db / 20); 0 for snr_db = +inf.
double noise_rms_for_snr(double peak, double snr_db);
void add_white_noise(std::span<double> x, double rms, std::mt19937_64& rng);

// First time the envelope of x (computed with an FFT Hilbert transform) reaches
// fraction * its peak, interpolated; NaN for an all-zero x.
double envelope_onset_s(std::span<const double> x, double t0_s, double dt_s, double fraction);

}  // namespace hvi::dsp
