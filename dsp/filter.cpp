#include "dsp/filter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace hvi::dsp {

namespace {

struct Biquad {
  double b0, b1, b2, a1, a2;  // normalised by a0

  void run(std::vector<double>& x) const {
    double x1 = 0.0, x2 = 0.0, y1 = 0.0, y2 = 0.0;
    for (double& v : x) {
      const double y = b0 * v + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = v;
      y2 = y1;
      y1 = y;
      v = y;
    }
  }
};

Biquad design(bool high_pass, double f0, double fs, double q) {
  const double w0 = 2.0 * std::numbers::pi * f0 / fs;
  const double c = std::cos(w0), alpha = std::sin(w0) / (2.0 * q);
  const double a0 = 1.0 + alpha;
  const double b0 = high_pass ? (1.0 + c) / 2.0 : (1.0 - c) / 2.0;
  const double b1 = high_pass ? -(1.0 + c) : 1.0 - c;
  return {b0 / a0, b1 / a0, b0 / a0, -2.0 * c / a0, (1.0 - alpha) / a0};
}

}  // namespace

std::vector<double> bandpass_zero_phase(std::span<const double> x, double dt_s, double lo_hz,
                                        double hi_hz) {
  const double fs = 1.0 / dt_s;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw InputError("--band", "needs a positive sample interval");
  if (!(lo_hz > 0.0) || !(hi_hz > lo_hz) || !(hi_hz < 0.5 * fs))
    throw InputError("--band", fmt::format("expected 0 < LO < HI < fs/2 = {:.6g} Hz, got {:.6g}, "
                                           "{:.6g}",
                                           0.5 * fs, lo_hz, hi_hz));
  const std::size_t n = x.size();
  if (n < 4) throw InputError("--band", "record too short to filter");
  // Butterworth 4th order = two biquads with Q = 1 / (2 cos(pi/8)), 1 / (2 cos(3 pi/8)).
  const std::array<double, 2> qs{1.0 / (2.0 * std::cos(std::numbers::pi / 8.0)),
                                 1.0 / (2.0 * std::cos(3.0 * std::numbers::pi / 8.0))};
  std::vector<Biquad> chain;
  for (double q : qs) chain.push_back(design(true, lo_hz, fs, q));
  for (double q : qs) chain.push_back(design(false, hi_hz, fs, q));

  const std::size_t pad = std::min(n - 1, static_cast<std::size_t>(std::ceil(3.0 * fs / lo_hz)));
  std::vector<double> y(n + 2 * pad);
  for (std::size_t i = 0; i < pad; ++i) {
    y[pad - 1 - i] = 2.0 * x[0] - x[i + 1];
    y[pad + n + i] = 2.0 * x[n - 1] - x[n - 2 - i];
  }
  std::copy(x.begin(), x.end(), y.begin() + static_cast<std::ptrdiff_t>(pad));
  for (const auto& b : chain) b.run(y);
  std::reverse(y.begin(), y.end());
  for (const auto& b : chain) b.run(y);
  std::reverse(y.begin(), y.end());
  return {y.begin() + static_cast<std::ptrdiff_t>(pad),
          y.begin() + static_cast<std::ptrdiff_t>(pad + n)};
}

}  // namespace hvi::dsp
