#include "dsp/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "dsp/fft_plan.hpp"

namespace hvi::dsp {

namespace {

constexpr const char* kWhere = "spectrum";

void check_finite(std::span<const double> x) {
  for (std::size_t j = 0; j < x.size(); ++j)
    if (!std::isfinite(x[j]))
      throw InputError(kWhere, "sample " + std::to_string(j) + " is not finite (NaN or Inf)");
}

}  // namespace

std::vector<double> window_values(std::size_t n, Window window, double tukey_alpha) {
  if (!(tukey_alpha >= 0.0 && tukey_alpha <= 1.0))
    throw InputError(kWhere, "tukey_alpha must be in [0, 1]");
  constexpr double two_pi = 2.0 * std::numbers::pi;
  std::vector<double> w(n, 1.0);
  const double denom = static_cast<double>(n) + 1.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double x = (static_cast<double>(j) + 1.0) / denom;  // in (0, 1), symmetric
    switch (window) {
      case Window::rectangular:
        break;
      case Window::hann:
        w[j] = 0.5 - 0.5 * std::cos(two_pi * x);
        break;
      case Window::hamming:
        w[j] = 0.54 - 0.46 * std::cos(two_pi * x);
        break;
      case Window::blackman:
        w[j] = 0.42 - 0.5 * std::cos(two_pi * x) + 0.08 * std::cos(2.0 * two_pi * x);
        break;
      case Window::tukey: {
        const double a = tukey_alpha;
        const double xe = std::min(x, 1.0 - x);  // distance to the nearer end, in [0, 1/2]
        if (a > 0.0 && xe < 0.5 * a) w[j] = 0.5 - 0.5 * std::cos(two_pi * xe / a);
        break;
      }
    }
  }
  return w;
}

struct SpectrumAnalyzer::Impl {
  std::size_t n = 0;
  std::size_t nfft = 0;
  double dt = 0.0;
  SpectrumOptions options;
  std::vector<double> w;
  double coherent = 0.0;  // sum w
  double power = 0.0;     // (1/n) sum w^2
  fft::Plan plan;
};

SpectrumAnalyzer::SpectrumAnalyzer(std::size_t n, double dt_s, SpectrumOptions options)
    : impl_(std::make_unique<Impl>()) {
  if (n == 0) throw InputError(kWhere, "no samples");
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw InputError(kWhere, "time step must be positive and finite");
  if (options.zero_pad_to != 0 && options.zero_pad_to < n)
    throw InputError(kWhere, "zero_pad_to (" + std::to_string(options.zero_pad_to) +
                                 ") is shorter than the trace (" + std::to_string(n) + " samples)");
  auto& d = *impl_;
  d.n = n;
  d.nfft = options.zero_pad_to == 0 ? n : options.zero_pad_to;
  d.dt = dt_s;
  d.options = options;
  d.w = window_values(n, options.window, options.tukey_alpha);
  for (double v : d.w) {
    d.coherent += v;
    d.power += v * v;
  }
  d.power /= static_cast<double>(n);
  // Plan on scratch arrays; compute() runs it on its own arrays (same fftw_malloc alignment).
  auto in = fft::alloc_real(d.nfft);
  auto out = fft::alloc_complex(d.nfft / 2 + 1);
  d.plan = fft::plan_r2c(d.nfft, in.get(), out.get(), fft::Effort::estimate);
}

SpectrumAnalyzer::~SpectrumAnalyzer() = default;
SpectrumAnalyzer::SpectrumAnalyzer(SpectrumAnalyzer&&) noexcept = default;
SpectrumAnalyzer& SpectrumAnalyzer::operator=(SpectrumAnalyzer&&) noexcept = default;

std::size_t SpectrumAnalyzer::samples() const {
  return impl_->n;
}
std::size_t SpectrumAnalyzer::fft_length() const {
  return impl_->nfft;
}
double SpectrumAnalyzer::dt_s() const {
  return impl_->dt;
}
const SpectrumOptions& SpectrumAnalyzer::options() const {
  return impl_->options;
}

Spectrum SpectrumAnalyzer::compute(std::span<const double> x) const {
  const auto& d = *impl_;
  if (x.size() != d.n)
    throw InputError(kWhere, "trace has " + std::to_string(x.size()) +
                                 " samples, analyser expects " + std::to_string(d.n));
  check_finite(x);
  double mean = 0.0;
  if (d.options.detrend) {
    // Pairwise-free compensated sum: long traces (1e7 samples) keep full precision.
    double s = 0.0, c = 0.0;
    for (double v : x) {
      const double y = v - c;
      const double t = s + y;
      c = (t - s) - y;
      s = t;
    }
    mean = s / static_cast<double>(d.n);
  }
  const std::size_t nb = d.nfft / 2 + 1;
  auto in = fft::alloc_real(d.nfft);
  auto out = fft::alloc_complex(nb);
  for (std::size_t j = 0; j < d.n; ++j) in[j] = (x[j] - mean) * d.w[j];
  std::fill(in.get() + d.n, in.get() + d.nfft, 0.0);
  fftw_execute_dft_r2c(d.plan.get(), in.get(), out.get());

  Spectrum s;
  s.df_hz = 1.0 / (static_cast<double>(d.nfft) * d.dt);
  s.f_hz.resize(nb);
  s.amplitude.resize(nb);
  s.energy.resize(nb);
  const double amp_scale = d.coherent > 0.0 ? 1.0 / d.coherent : 0.0;
  const double energy_scale = d.power > 0.0 ? d.dt * d.dt / d.power : 0.0;
  const bool even = d.nfft % 2 == 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const double c = (k == 0 || (even && k == nb - 1)) ? 1.0 : 2.0;
    const double re = out[k][0], im = out[k][1];
    const double m2 = re * re + im * im;
    s.f_hz[k] = static_cast<double>(k) * s.df_hz;
    s.amplitude[k] = c * std::sqrt(m2) * amp_scale;
    s.energy[k] = c * m2 * energy_scale;
  }
  return s;
}

Spectrum spectrum(std::span<const double> x, double dt_s, const SpectrumOptions& options) {
  return SpectrumAnalyzer(x.size(), dt_s, options).compute(x);
}

double peak_frequency_hz(const Spectrum& s, double f_min_hz) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t nb = s.amplitude.size();
  if (nb == 0 || s.f_hz.size() != nb) return nan;
  std::size_t k0 = 0;
  while (k0 < nb && s.f_hz[k0] < f_min_hz) ++k0;
  if (k0 == nb) return nan;
  std::size_t kp = k0;
  for (std::size_t k = k0 + 1; k < nb; ++k)
    if (s.amplitude[k] > s.amplitude[kp]) kp = k;
  if (!(s.amplitude[kp] > 0.0)) return nan;
  if (kp == 0 || kp + 1 >= nb) return s.f_hz[kp];
  const double a = s.amplitude[kp - 1], b = s.amplitude[kp], c = s.amplitude[kp + 1];
  double delta = 0.0;
  if (a > 0.0 && c > 0.0) {
    const double la = std::log(a), lb = std::log(b), lc = std::log(c);
    const double den = la - 2.0 * lb + lc;
    if (den < 0.0) delta = 0.5 * (la - lc) / den;
  } else {
    const double den = a - 2.0 * b + c;
    if (den < 0.0) delta = 0.5 * (a - c) / den;
  }
  delta = std::clamp(delta, -0.5, 0.5);
  return s.f_hz[kp] + delta * s.df_hz;
}

double energy_fraction_below(const Spectrum& s, double f_hz) {
  double below = 0.0, total = 0.0;
  for (std::size_t k = 0; k < s.energy.size() && k < s.f_hz.size(); ++k) {
    total += s.energy[k];
    if (s.f_hz[k] < f_hz) below += s.energy[k];
  }
  if (!(total > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return below / total;
}

}  // namespace hvi::dsp
