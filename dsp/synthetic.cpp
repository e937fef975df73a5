#include "dsp/synthetic.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <complex>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>

#include <fftw3.h>

#include "core/error.hpp"
#include "dsp/fft_plan.hpp"

namespace hvi::dsp {
namespace {

constexpr double kPi = std::numbers::pi;

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};

// Real-to-complex and complex-to-real transforms of one length, planned once.
class RealFft {
 public:
  explicit RealFft(std::size_t n) : n_(n) {
    real_.reset(static_cast<double*>(fftw_malloc(sizeof(double) * n)));
    spec_.reset(static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * (n / 2 + 1))));
    full_.reset(static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * n)));
    if (!real_ || !spec_ || !full_) throw std::bad_alloc();
    std::lock_guard lock(fft::planner_mutex());  // the planner is not thread-safe
    const int ni = static_cast<int>(n);
    forward_ = fftw_plan_dft_r2c_1d(ni, real_.get(), spec_.get(), FFTW_ESTIMATE);
    backward_ = fftw_plan_dft_c2r_1d(ni, spec_.get(), real_.get(), FFTW_ESTIMATE);
    analytic_ = fftw_plan_dft_1d(ni, full_.get(), full_.get(), FFTW_BACKWARD, FFTW_ESTIMATE);
  }
  ~RealFft() {
    std::lock_guard lock(fft::planner_mutex());  // the planner is not thread-safe
    fftw_destroy_plan(forward_);
    fftw_destroy_plan(backward_);
    fftw_destroy_plan(analytic_);
  }
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  std::size_t size() const { return n_; }
  double* real() { return real_.get(); }
  std::complex<double>* spectrum() { return reinterpret_cast<std::complex<double>*>(spec_.get()); }
  void forward() { fftw_execute(forward_); }
  // Leaves the spectrum intact (c2r destroys its input, so work on a copy).
  void backward_into(std::vector<double>& out, std::size_t count) {
    std::vector<std::complex<double>> keep(spectrum(), spectrum() + n_ / 2 + 1);
    fftw_execute(backward_);
    std::copy(keep.begin(), keep.end(), spectrum());
    out.assign(real(), real() + count);
    const double scale = 1.0 / static_cast<double>(n_);
    for (auto& v : out) v *= scale;
  }
  // Envelope |x + i H[x]| of the signal whose one-sided spectrum is current.
  std::vector<double> envelope(std::size_t count) {
    auto* z = reinterpret_cast<std::complex<double>*>(full_.get());
    const std::size_t half = n_ / 2;
    const auto* s = spectrum();
    z[0] = s[0];
    for (std::size_t j = 1; j < half; ++j) z[j] = 2.0 * s[j];
    z[half] = s[half];
    for (std::size_t j = half + 1; j < n_; ++j) z[j] = 0.0;
    fftw_execute(analytic_);
    std::vector<double> env(count);
    const double scale = 1.0 / static_cast<double>(n_);
    for (std::size_t k = 0; k < count; ++k) env[k] = std::abs(z[k]) * scale;
    return env;
  }

 private:
  std::size_t n_;
  std::unique_ptr<double, FftwFree> real_;
  std::unique_ptr<fftw_complex, FftwFree> spec_;
  std::unique_ptr<fftw_complex, FftwFree> full_;
  fftw_plan forward_{};
  fftw_plan backward_{};
  fftw_plan analytic_{};
};

double onset_from_envelope(const std::vector<double>& env, double t0_s, double dt_s,
                           double fraction) {
  const auto peak_it = std::max_element(env.begin(), env.end());
  if (peak_it == env.end() || !(*peak_it > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double level = fraction * *peak_it;
  for (std::size_t k = 0; k < env.size(); ++k) {
    if (env[k] >= level) {
      if (k == 0) return t0_s;
      const double a = env[k - 1], b = env[k];
      const double u = (level - a) / (b - a);
      return t0_s + (static_cast<double>(k - 1) + u) * dt_s;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();  // unreachable: the peak itself qualifies
}

void check_pulse(const SourcePulse& p, const char* name) {
  if (!(p.centre_hz > 0.0) || !std::isfinite(p.centre_hz))
    throw InputError(name, "centre frequency must be positive");
  if (!(p.cycles > 0.0) || !std::isfinite(p.cycles))
    throw InputError(name, "cycle count must be positive");
  if (!std::isfinite(p.start_s)) throw InputError(name, "start time must be finite");
}

}  // namespace

double SourcePulse::operator()(double t_s) const {
  const double u = t_s - start_s;
  const double T = duration_s();
  if (u <= 0.0 || u >= T) return 0.0;
  const double w = std::sin(kPi * u / T);
  return w * w * std::sin(2.0 * kPi * centre_hz * u);
}

double rayleigh_speed_approx(double shear_speed_m_s, double poisson_ratio) {
  return shear_speed_m_s * (0.862 + 1.14 * poisson_ratio) / (1.0 + poisson_ratio);
}

PhaseVelocity closed_form_s0(double plate_speed_m_s, double rayleigh_speed_m_s, double thickness_m,
                             double poisson_ratio) {
  if (!(plate_speed_m_s > rayleigh_speed_m_s) || !(rayleigh_speed_m_s > 0.0) ||
      !(thickness_m > 0.0))
    throw InputError("closed_form_s0", "need plate speed > Rayleigh speed > 0 and thickness > 0");
  const double nu = poisson_ratio;
  const double a = nu * nu / (6.0 * (1.0 - nu) * (1.0 - nu));
  const double beta = a * plate_speed_m_s / (plate_speed_m_s - rayleigh_speed_m_s);
  return [=](double f_hz) {
    const double x = kPi * f_hz * thickness_m / plate_speed_m_s;
    return rayleigh_speed_m_s + (plate_speed_m_s - rayleigh_speed_m_s) / (1.0 + beta * x * x);
  };
}

PhaseVelocity closed_form_a0(double plate_speed_m_s, double rayleigh_speed_m_s,
                             double thickness_m) {
  if (!(plate_speed_m_s > 0.0) || !(rayleigh_speed_m_s > 0.0) || !(thickness_m > 0.0))
    throw InputError("closed_form_a0", "speeds and thickness must be positive");
  // (D / rho d)^(1/4) = (c_p^2 d^2 / 12)^(1/4)
  const double k4 = std::sqrt(plate_speed_m_s * thickness_m / std::sqrt(12.0));
  return [=](double f_hz) {
    const double cf = std::sqrt(2.0 * kPi * std::max(f_hz, 0.0)) * k4;
    if (cf <= 0.0) return 0.0;
    return 1.0 / std::sqrt(1.0 / (cf * cf) + 1.0 / (rayleigh_speed_m_s * rayleigh_speed_m_s));
  };
}

double noise_rms_for_snr(double peak, double snr_db) {
  if (std::isinf(snr_db) && snr_db > 0) return 0.0;
  if (!std::isfinite(snr_db)) throw InputError("snr_db", "must be finite or +inf");
  return std::abs(peak) / std::pow(10.0, snr_db / 20.0);
}

void add_white_noise(std::span<double> x, double rms, std::mt19937_64& rng) {
  if (!(rms > 0.0)) return;
  std::normal_distribution<double> n(0.0, rms);
  for (auto& v : x) v += n(rng);
}

double envelope_onset_s(std::span<const double> x, double t0_s, double dt_s, double fraction) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  RealFft fft(std::bit_ceil(2 * x.size()));
  std::fill(fft.real(), fft.real() + fft.size(), 0.0);
  std::copy(x.begin(), x.end(), fft.real());
  fft.forward();
  return onset_from_envelope(fft.envelope(x.size()), t0_s, dt_s, fraction);
}

LambSignal synthesize_lamb(const LambSignalOptions& o) {
  if (!(o.dt_s > 0.0) || !std::isfinite(o.dt_s)) throw InputError("dt_s", "must be positive");
  if (o.samples == 0) throw InputError("samples", "must be at least 1");
  if (!(o.distance_m > 0.0) || !std::isfinite(o.distance_m))
    throw InputError("distance_m", "must be positive");
  if (!(o.reference_distance_m > 0.0)) throw InputError("reference_distance_m", "must be positive");
  if (!(o.s0_to_a0_ratio > 0.0) || !std::isfinite(o.s0_to_a0_ratio))
    throw InputError("s0_to_a0_ratio", "must be positive");
  if (!(o.highpass_hz >= 0.0)) throw InputError("highpass_hz", "must be >= 0");
  if (!(o.onset_fraction > 0.0 && o.onset_fraction < 1.0))
    throw InputError("onset_fraction", "must be in (0, 1)");
  check_pulse(o.s0_pulse, "s0_pulse");
  check_pulse(o.a0_pulse, "a0_pulse");

  const double cT = kAl2024ShearSpeed, nu = kAl2024Poisson;
  const double cR = rayleigh_speed_approx(cT, nu);
  const PhaseVelocity s0_phase =
      o.s0_phase ? o.s0_phase : closed_form_s0(kAl2024PlateSpeed, cR, 0.002, nu);
  const PhaseVelocity a0_phase =
      o.a0_phase ? o.a0_phase : closed_form_a0(kAl2024PlateSpeed, cR, 0.002);

  const std::size_t n = o.samples;
  // Energy that arrives later than one DFT period wraps round onto the record.
  // The period therefore covers the record plus the travel time at the phase
  // speed of the slowest mode at f_hp / 10 (below it the high-pass and the
  // zero-mean pulse leave < 1e-3 of the amplitude; group >= phase speed for
  // both modes, so this bounds the group delay), and at least 4x the record.
  const double f_low = o.highpass_hz > 0.0 ? 0.1 * o.highpass_hz : 1e3;
  const double c_low = std::min(s0_phase(f_low), a0_phase(f_low));
  const double t_rec = o.t0_s + static_cast<double>(n) * o.dt_s;
  double span_s = static_cast<double>(4 * n) * o.dt_s;
  if (c_low > 0.0 && std::isfinite(c_low))
    span_s = std::max(span_s, std::max(t_rec, 0.0) + o.distance_m / c_low);
  const double want = std::min(span_s / o.dt_s, static_cast<double>(std::size_t{1} << 27));
  RealFft fft(std::max<std::size_t>(std::bit_ceil(static_cast<std::size_t>(want) + 1), 64));
  const std::size_t nf = fft.size();
  const double df = 1.0 / (static_cast<double>(nf) * o.dt_s);
  const double spread =
      o.geometric_spreading ? std::sqrt(o.reference_distance_m / o.distance_m) : 1.0;

  LambSignal out;
  auto propagate = [&](const SourcePulse& pulse, const PhaseVelocity& phase, double amp,
                       std::vector<double>& dst, bool want_envelope) {
    for (std::size_t k = 0; k < nf; ++k)
      fft.real()[k] = pulse(o.t0_s + static_cast<double>(k) * o.dt_s);
    fft.forward();
    auto* s = fft.spectrum();
    for (std::size_t j = 0; j <= nf / 2; ++j) {
      const double f = static_cast<double>(j) * df;
      double h = 1.0;
      if (o.highpass_hz > 0.0 && f < o.highpass_hz) {
        const double u = std::sin(0.5 * kPi * f / o.highpass_hz);
        h = u * u;
      }
      if (j == 0 || h == 0.0) {
        s[j] = 0.0;
        continue;
      }
      const double c = phase(f);
      if (!(c > 0.0) || !std::isfinite(c))
        throw InputError("phase velocity",
                         "non-positive or non-finite at f = " + std::to_string(f) + " Hz");
      const double arg = -2.0 * kPi * f * o.distance_m / c;
      s[j] *= amp * spread * h * std::complex<double>(std::cos(arg), std::sin(arg));
    }
    s[nf / 2] = s[nf / 2].real();  // the Nyquist bin of a real signal is real
    fft.backward_into(dst, n);
    if (want_envelope) {
      const auto env = fft.envelope(n);
      out.s0_onset_s = onset_from_envelope(env, o.t0_s, o.dt_s, o.onset_fraction);
    }
  };
  propagate(o.s0_pulse, s0_phase, o.amplitude, out.s0, true);
  propagate(o.a0_pulse, a0_phase, o.amplitude / o.s0_to_a0_ratio, out.a0, false);

  for (double v : out.s0) out.s0_peak = std::max(out.s0_peak, std::abs(v));
  out.noise_rms = noise_rms_for_snr(out.s0_peak, o.snr_db);
  out.noisy.resize(n);
  for (std::size_t k = 0; k < n; ++k) out.noisy[k] = out.s0[k] + out.a0[k];
  std::mt19937_64 rng(o.seed);
  add_white_noise(out.noisy, out.noise_rms, rng);
  return out;
}

}  // namespace hvi::dsp
