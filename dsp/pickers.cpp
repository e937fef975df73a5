#include "dsp/pickers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <queue>

#include <fmt/format.h>

#include "core/error.hpp"
#include "dsp/filter.hpp"
#include "dsp/mode_split.hpp"

namespace hvi::dsp {
namespace {

using Index = std::ptrdiff_t;

// z with P(Z > z) = p for a standard normal Z (Newton on log Q(z)).
double upper_normal_quantile(double p) {
  if (p >= 0.5) return 0.0;
  double z = std::sqrt(-2.0 * std::log(p));
  for (int it = 0; it < 50; ++it) {
    const double q = 0.5 * std::erfc(z / std::sqrt(2.0));
    const double phi = std::exp(-0.5 * z * z) / std::sqrt(2.0 * 3.14159265358979323846);
    const double step = (std::log(q) - std::log(p)) * q / phi;
    z += step;
    if (std::abs(step) < 1e-10) break;
  }
  return z;
}

// Everything the four methods share for one trace.
struct Prepared {
  std::vector<double> y;       // x minus the pre-trigger mean
  std::vector<double> energy;  // E_k: centred moving mean of y^2 over m samples / sigma_e^2
  double sigma2 = 0.0;         // pre-trigger mean square of y
  double sigma_e = 0.0;
  double e_min = 0.0;  // detection floor of E
  Index n = 0, n_pre = 0, n_noise = 0, m = 1;
  bool dead = true;
};

Index samples_of(double seconds, double dt, Index at_least) {
  const double v = std::round(seconds / dt);
  if (!(v < 1e15)) return std::numeric_limits<Index>::max() / 4;
  return std::max(at_least, static_cast<Index>(v));
}

void centred_moving_mean(const std::vector<double>& v2, Index m, std::vector<double>& out) {
  const Index n = static_cast<Index>(v2.size());
  out.assign(v2.size(), 0.0);
  const Index half = m / 2;
  // NoiseSpan [k - half, k - half + m), clipped; the running sum is recomputed
  // every 4096 steps so rounding cannot accumulate over 1e7 samples.
  double sum = 0.0;
  Index lo = 0, hi = 0;  // current window [lo, hi)
  for (Index k = 0; k < n; ++k) {
    const Index a = std::max<Index>(0, k - half), b = std::min(n, k - half + m);
    if ((k & 4095) == 0) {
      sum = 0.0;
      for (Index i = a; i < b; ++i) sum += v2[i];
    } else {
      while (hi < b) sum += v2[hi++];
      while (lo < a) sum -= v2[lo++];
    }
    lo = a;
    hi = b;
    out[k] = std::max(0.0, sum) / static_cast<double>(b - a);
  }
}

// Running median of a growing sequence (two heaps), for the quiet lead-in.
class RunningMedian {
 public:
  void push(double v) {
    if (low_.empty() || v <= low_.top())
      low_.push(v);
    else
      high_.push(v);
    if (low_.size() > high_.size() + 1) {
      high_.push(low_.top());
      low_.pop();
    } else if (high_.size() > low_.size()) {
      low_.push(high_.top());
      high_.pop();
    }
  }
  double median() const {
    if (low_.size() == high_.size()) return 0.5 * (low_.top() + high_.top());
    return low_.top();
  }

 private:
  std::priority_queue<double> low_;
  std::priority_queue<double, std::vector<double>, std::greater<>> high_;
};

double block_power(std::span<const double> x, Index j, Index b, double dc) {
  double e = 0.0;
  for (Index k = j * b; k < (j + 1) * b; ++k) e += (x[k] - dc) * (x[k] - dc);
  return e / static_cast<double>(b);
}

// Median of the first eight block means: the DC of a record that starts quiet.
double lead_in_dc(std::span<const double> x, Index b) {
  std::array<double, 8> means{};
  for (Index j = 0; j < 8; ++j) {
    double m = 0.0;
    for (Index k = j * b; k < (j + 1) * b; ++k) m += x[k];
    means[static_cast<std::size_t>(j)] = m / static_cast<double>(b);
  }
  std::sort(means.begin(), means.end());
  return 0.5 * (means[3] + means[4]);
}

struct NoiseSpan {
  Index noise_end = 0, search_from = 0;
  const char* source = "";
  Index block = 0;  // > 0: noise statistics from the quiet blocks of this size only
  Index noise_begin = 0;
};

NoiseSpan find_noise_window(std::span<const double> x, double t0, double dt, const PickOptions& o,
                            std::optional<double> trigger_s) {
  const Index n = static_cast<Index>(x.size());
  const Index tenth = n / 10;
  if (o.noise_span_s) {
    auto at = [&](double t) {
      const double k = std::clamp((t - t0) / dt, 0.0, static_cast<double>(n));
      return static_cast<Index>(k);
    };
    const Index a = at(o.noise_span_s->first), b = at(o.noise_span_s->second);
    return {b, b, "span", 0, std::min(a, b)};
  }
  if (o.pre_trigger_s > 0.0) {
    const Index k = std::min(n, samples_of(o.pre_trigger_s, dt, 1));
    return {k, k, "option"};
  }
  if (trigger_s && std::isfinite(*trigger_s)) {
    const double k = (*trigger_s - t0) / dt - o.noise_guard_s / dt;
    if (k >= 4.0 && k < static_cast<double>(n)) {
      const auto ki = static_cast<Index>(k);
      return {ki, ki, "trigger"};
    }
  }
  const Index b = std::max<Index>(16, samples_of(o.sta_s, dt, 1));
  const Index blocks = n / b;
  if (blocks < 8) return {tenth, tenth, "10 %"};
  // Mean square about the lead-in's DC per block, so a slow swing (A0, drift)
  // counts as much as a fast one.
  const double dc = lead_in_dc(x, b);
  RunningMedian ref;
  for (Index j = 0; j < blocks; ++j) {
    const double e = block_power(x, j, b, dc);
    if (j >= 4 && e > o.excursion_ratio * ref.median()) {
      const Index end = (j - 1) * b;
      return end >= 4 * b ? NoiseSpan{end, 0, "lead-in", b} : NoiseSpan{tenth, tenth, "10 %"};
    }
    ref.push(e);
  }
  return {n, 0, "whole record", b};
}

// Mean and mean square of the noise window; with w.block > 0, of its quiet
// blocks only (power about the DC at most 2.5 x the lower quartile, which
// keeps 99 % of the blocks of white noise), so arrivals inside the window do
// not inflate it.
std::pair<double, double> noise_moments(std::span<const double> x, const NoiseSpan& w) {
  if (w.block == 0) {
    double mu = 0.0, s2 = 0.0;
    const auto count = static_cast<double>(w.noise_end - w.noise_begin);
    for (Index k = w.noise_begin; k < w.noise_end; ++k) mu += x[k];
    mu /= count;
    for (Index k = w.noise_begin; k < w.noise_end; ++k) s2 += (x[k] - mu) * (x[k] - mu);
    return {mu, s2 / count};
  }
  std::vector<Index> keep;
  {
    const Index b = w.block, blocks = w.noise_end / b;
    const double dc = lead_in_dc(x, b);
    std::vector<double> power(static_cast<std::size_t>(blocks));
    for (Index j = 0; j < blocks; ++j) power[j] = block_power(x, j, b, dc);
    std::vector<double> sorted = power;
    std::nth_element(sorted.begin(), sorted.begin() + blocks / 4, sorted.end());
    const double limit = 2.5 * sorted[static_cast<std::size_t>(blocks / 4)];
    for (Index j = 0; j < blocks; ++j)
      if (power[j] <= limit) keep.push_back(j);
  }
  const Index len = w.block;
  double mu = 0.0, s2 = 0.0, count = 0.0;
  for (const Index j : keep)
    for (Index k = j * len; k < (j + 1) * len; ++k) {
      mu += x[k];
      count += 1.0;
    }
  mu /= count;
  for (const Index j : keep)
    for (Index k = j * len; k < (j + 1) * len; ++k) s2 += (x[k] - mu) * (x[k] - mu);
  return {mu, s2 / count};
}

Prepared prepare(std::span<const double> x, double t0, double dt, const PickOptions& o,
                 std::optional<double> trigger_s) {
  Prepared p;
  p.n = static_cast<Index>(x.size());
  const NoiseSpan w = find_noise_window(x, t0, dt, o, trigger_s);
  p.n_noise = w.noise_end - w.noise_begin;
  p.n_pre = w.search_from;
  if (p.n_noise < 4 || p.n - p.n_pre < 4) return p;
  const auto [mu, var] = noise_moments(x, w);
  p.y.resize(x.size());
  double xmax = 0.0;
  for (Index k = 0; k < p.n; ++k) {
    p.y[k] = x[k] - mu;
    xmax = std::max(xmax, std::abs(x[k]));
  }
  if (o.band_hz) p.y = bandpass_zero_phase(p.y, dt, o.band_hz->first, o.band_hz->second);
  double ymax = 0.0;
  for (Index k = 0; k < p.n; ++k) ymax = std::max(ymax, std::abs(p.y[k]));
  if (!(ymax > 0.0) || ymax <= 1e-9 * xmax) return p;
  if (o.band_hz) {
    const auto filtered = noise_moments(p.y, w);
    p.sigma2 = filtered.second + filtered.first * filtered.first;
  } else {
    p.sigma2 = var;
  }
  p.sigma_e = std::max(std::sqrt(p.sigma2), o.noise_floor_fraction * ymax);
  p.m = std::min(samples_of(o.sta_s, dt, 1), p.n);

  std::vector<double> y2(x.size());
  for (Index k = 0; k < p.n; ++k) y2[k] = p.y[k] * p.y[k];
  centred_moving_mean(y2, p.m, p.energy);
  const double s2 = p.sigma_e * p.sigma_e;
  for (auto& e : p.energy) e /= s2;

  const double md = static_cast<double>(p.m);
  const double windows = std::max(1.0, static_cast<double>(p.n - p.n_pre) / md);
  const double z = upper_normal_quantile(o.false_alarm / windows);
  const double c = 2.0 / (9.0 * md);
  const double wh = std::max(0.0, 1.0 - c + z * std::sqrt(c));
  p.e_min = wh * wh * wh * (1.0 + 3.0 * std::sqrt(2.0 / static_cast<double>(p.n_noise)));
  const double e_max = *std::max_element(p.energy.begin() + p.n_pre, p.energy.end());
  p.dead = !(e_max >= p.e_min);
  return p;
}

// Fractional sample index of the threshold onset, or nullopt.
std::optional<double> threshold_onset(const Prepared& p, double factor, Index from) {
  const double level = factor * p.sigma_e;
  for (Index k = std::max(from, std::max<Index>(p.n_pre, 1)); k < p.n; ++k) {
    const double a = std::abs(p.y[k]);
    if (a >= level) {
      const double b = std::abs(p.y[k - 1]);
      if (b >= level || a == b) return static_cast<double>(k);
      return static_cast<double>(k - 1) + (level - b) / (a - b);
    }
  }
  return std::nullopt;
}

// Runs the recursive STA/LTA once; each trigger is backtracked to its onset
// (at most n_sta samples back) and offered to accept(onset); after a rejected
// trigger the scan goes on with the next sample.
template <class Accept>
std::optional<Index> sta_lta_onset(const Prepared& p, double dt, const PickOptions& o,
                                   Accept&& accept) {
  const Index n_sta = samples_of(o.sta_s, dt, 1);
  const double cs = 1.0 / static_cast<double>(n_sta);
  const double cl = 1.0 / static_cast<double>(samples_of(o.lta_s, dt, 1));
  const double floor = p.sigma_e * p.sigma_e;
  double sta = std::max(p.sigma2, floor), lta = sta;
  std::vector<double> ratio(static_cast<std::size_t>(p.n));
  Index resume = p.n_pre;
  for (Index k = 0; k < p.n; ++k) {
    const double e = p.y[k] * p.y[k];
    sta += (e - sta) * cs;
    lta += (e - lta) * cl;
    ratio[k] = sta / std::max(lta, floor);
    if (k >= resume && ratio[k] >= o.trigger_ratio) {
      const Index stop = std::max<Index>(0, k - n_sta);
      Index onset = stop;
      for (Index j = k; j > stop; --j)
        if (ratio[j - 1] <= 1.0) {
          onset = j;
          break;
        }
      if (accept(onset)) return onset;
      resume = k + 1;
    }
  }
  return std::nullopt;
}

// [lo, hi) of the AIC/Hinkley window around an initial onset.
std::pair<Index, Index> window_around(const Prepared& p, Index k0, double dt,
                                      const PickOptions& o) {
  const Index half = std::max<Index>(8, samples_of(0.5 * o.aic_window_s, dt, 1));
  const Index lo = std::max<Index>(0, k0 - half);
  const Index hi = std::min(p.n, k0 + half);
  return {lo, hi};
}

struct WindowPick {
  Index onset = 0;
  double sharpness = 1.0;
};

WindowPick aic_onset(const Prepared& p, Index lo, Index hi) {
  const Index len = hi - lo;
  std::vector<double> s1(static_cast<std::size_t>(len + 1), 0.0), s2(s1.size(), 0.0);
  for (Index i = 0; i < len; ++i) {
    const double v = p.y[lo + i];
    s1[i + 1] = s1[i] + v;
    s2[i + 1] = s2[i] + v * v;
  }
  const double vfloor = 1e-24 * p.sigma_e * p.sigma_e;
  auto var = [&](Index a, Index b) {  // variance of w_a..w_{b-1}
    const double cnt = static_cast<double>(b - a);
    const double mean = (s1[b] - s1[a]) / cnt;
    return std::max((s2[b] - s2[a]) / cnt - mean * mean, 0.0) + vfloor;
  };
  std::vector<double> aic(static_cast<std::size_t>(len), std::numeric_limits<double>::infinity());
  Index best = 2;
  for (Index j = 2; j <= len - 2; ++j) {
    aic[j] = static_cast<double>(j) * std::log(var(0, j)) +
             static_cast<double>(len - j) * std::log(var(j, len));
    if (aic[j] < aic[best]) best = j;
  }
  WindowPick w;
  w.onset = lo + best;
  const Index h = std::max<Index>(2, p.m / 4);
  const double left = best - h >= 2 ? aic[best - h] : aic[2];
  const double right = best + h <= len - 2 ? aic[best + h] : aic[len - 2];
  const double d = std::max(0.0, std::min(left, right) - aic[best]);
  w.sharpness = 1.0 - std::exp(-d / 10.0);
  return w;
}

Index hinkley_onset(const Prepared& p, Index lo, Index hi) {
  double mean2 = 0.0;
  for (Index i = lo; i < hi; ++i) mean2 += p.y[i] * p.y[i];
  mean2 /= static_cast<double>(hi - lo);
  const double delta = p.sigma_e * std::sqrt(mean2);
  double s = 0.0, best_s = 0.0;
  Index best = lo;
  for (Index i = lo; i < hi; ++i) {
    s += p.y[i] * p.y[i] - delta;
    if (s < best_s) {
      best_s = s;
      best = i + 1;
    }
  }
  return std::min(best, hi - 1);
}

double snr_quality(const Prepared& p, double onset) {
  const Index a = std::clamp<Index>(static_cast<Index>(std::floor(onset)), 0, p.n - 1);
  const Index len = 2 * p.m;
  const Index b = std::min(p.n, a + len + 1);
  const double e_on = *std::max_element(p.energy.begin() + a, p.energy.begin() + b);
  if (!(e_on > p.e_min)) return 0.0;
  return std::clamp(10.0 * std::log10(e_on / p.e_min) / 30.0, 0.0, 1.0);
}

// True when the packet starting at `onset` rises above the detection floor.
bool confirmed(const Prepared& p, double onset) {
  return snr_quality(p, std::max(0.0, onset)) > 0.0;
}

// The first threshold / STA-LTA onset whose packet is confirmed: a trigger on a
// noise excursion is skipped and the search goes on after it.
std::optional<double> first_threshold(const Prepared& p, double factor) {
  Index from = p.n_pre;
  for (;;) {
    const auto t = threshold_onset(p, factor, from);
    if (!t) return std::nullopt;
    if (confirmed(p, *t)) return t;
    from = static_cast<Index>(std::ceil(*t)) + p.m;
  }
}

std::optional<Index> first_sta_lta(const Prepared& p, double dt, const PickOptions& o) {
  return sta_lta_onset(p, dt, o, [&](Index k) { return confirmed(p, static_cast<double>(k)); });
}

// Initial onset for the two-step methods and the screening window.
std::optional<Index> coarse_onset(const Prepared& p, double dt, const PickOptions& o) {
  if (auto k = first_sta_lta(p, dt, o)) return k;
  if (auto t = first_threshold(p, o.threshold_factor)) return static_cast<Index>(*t);
  return std::nullopt;
}

// Zeroes p.y after the first packet; returns [start, end] sample indices.
std::optional<std::pair<Index, Index>> screen(Prepared& p, double dt, const PickOptions& o) {
  const auto k0 = coarse_onset(p, dt, o);
  if (!k0) return std::nullopt;
  const Index span_max = samples_of(o.screen_max_s, dt, 1);
  const Index stop = std::min(p.n, *k0 + span_max);
  Index peak = *k0;
  for (Index k = *k0; k < stop; ++k)
    if (p.energy[k] > p.energy[peak]) peak = k;
  // energy is relative to sigma_e^2, so the RMS criterion becomes an energy one.
  const double frac = o.screen_fraction;
  const double level = std::max(frac * frac * p.energy[peak], 4.0);
  Index end = stop - 1;
  for (Index k = peak; k < stop; ++k)
    if (p.energy[k] < level) {
      end = k;
      break;
    }
  for (Index k = end + 1; k < p.n; ++k) p.y[k] = 0.0;
  for (Index k = end + 1; k < p.n; ++k) p.energy[k] = 0.0;
  return std::make_pair(*k0, end);
}

// Constant-fraction time on the rising edge of the lobe (run of one sign) that
// holds the crossing at fractional index `crossing`.
double cfd_onset(const Prepared& p, double crossing, double dt, const PickOptions& o) {
  const Index k = std::clamp<Index>(static_cast<Index>(std::ceil(crossing)), 0, p.n - 1);
  const double sgn = p.y[k] >= 0.0 ? 1.0 : -1.0;
  const Index max_lobe = samples_of(o.lta_s, dt, 2);
  Index b = k, e = k;
  while (b > 0 && sgn * p.y[b - 1] > 0.0 && k - b < max_lobe) --b;
  while (e + 1 < p.n && sgn * p.y[e + 1] > 0.0 && e - k < max_lobe) ++e;
  double peak = 0.0;
  for (Index i = k; i <= e; ++i) peak = std::max(peak, sgn * p.y[i]);
  const double level = o.cfd_fraction * peak;
  for (Index i = b; i <= e; ++i) {
    const double c = sgn * p.y[i];
    if (c >= level) {
      if (i == 0) return 0.0;
      const double a = sgn * p.y[i - 1];
      return c > a ? static_cast<double>(i - 1) + (level - a) / (c - a) : static_cast<double>(i);
    }
  }
  return crossing;
}

void validate(std::span<const double> x, double dt, const PickOptions& o) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InputError("pick", "sampling interval must be positive");
  for (std::size_t k = 0; k < x.size(); ++k)
    if (!std::isfinite(x[k]))
      throw InputError("pick", fmt::format("sample {} of the trace is not finite ({})", k, x[k]));
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw InputError(name, "must be positive");
  };
  positive(o.threshold_factor, "threshold_factor");
  positive(o.hit_factor, "hit_factor");
  positive(o.excursion_ratio, "excursion_ratio");
  if (!(o.noise_guard_s >= 0.0) || !std::isfinite(o.noise_guard_s))
    throw InputError("noise_guard_s", "must be >= 0");
  if (!(o.cfd_fraction > 0.0 && o.cfd_fraction <= 1.0))
    throw InputError("cfd_fraction", "must be in (0, 1]");
  positive(o.sta_s, "sta_s");
  positive(o.lta_s, "lta_s");
  positive(o.aic_window_s, "aic_window_s");
  positive(o.screen_max_s, "screen_max_s");
  if (!(o.trigger_ratio > 1.0)) throw InputError("trigger_ratio", "must exceed 1");
  if (!(o.lta_s > o.sta_s)) throw InputError("lta_s", "must exceed sta_s");
  if (!(o.false_alarm > 0.0 && o.false_alarm < 0.5))
    throw InputError("false_alarm", "must be in (0, 0.5)");
  if (!(o.pre_trigger_s >= 0.0)) throw InputError("pre_trigger_s", "must be >= 0");
  if (o.noise_span_s &&
      !(std::isfinite(o.noise_span_s->first) && std::isfinite(o.noise_span_s->second)))
    throw InputError("noise_span_s", "must be finite times");
  if (!(o.screen_fraction > 0.0 && o.screen_fraction < 1.0))
    throw InputError("screen_fraction", "must be in (0, 1)");
  if (!(o.min_quality >= 0.0 && o.min_quality <= 1.0))
    throw InputError("min_quality", "must be in [0, 1]");
}

}  // namespace

PickMethod parse_pick_method(std::string_view name) {
  std::string n(name.substr(0, 40));
  std::replace(n.begin(), n.end(), '_', '-');
  if (n == "threshold-cfd") return PickMethod::threshold_cfd;
  if (n == "threshold-aic") return PickMethod::threshold_aic;
  if (n == "aic") return PickMethod::aic;
  if (n == "sta-lta") return PickMethod::sta_lta;
  if (n == "threshold") return PickMethod::threshold;
  if (n == "hinkley") return PickMethod::hinkley;
  throw InputError("--method", "unknown pick method '" + n +
                                   "' (expected threshold-cfd, threshold-aic, threshold, "
                                   "sta-lta, aic or hinkley)");
}

std::string to_string(PickMethod method) {
  switch (method) {
    case PickMethod::threshold_cfd:
      return "threshold-cfd";
    case PickMethod::threshold_aic:
      return "threshold-aic";
    case PickMethod::threshold:
      return "threshold";
    case PickMethod::sta_lta:
      return "sta-lta";
    case PickMethod::aic:
      return "aic";
    case PickMethod::hinkley:
      return "hinkley";
  }
  return "unknown";
}

Pick pick_arrival(std::span<const double> x, double t0_s, double dt_s, const PickOptions& o,
                  std::optional<double> trigger_s) {
  validate(x, dt_s, o);
  Prepared p = prepare(x, t0_s, dt_s, o, trigger_s);
  if (p.dead) return {};
  if (o.screen_s0 && !screen(p, dt_s, o)) return {};

  std::optional<double> onset;  // fractional sample index
  double sharpness = 1.0;
  switch (o.method) {
    case PickMethod::threshold_cfd:
      if (const auto c = first_threshold(p, o.hit_factor)) onset = cfd_onset(p, *c, dt_s, o);
      break;
    case PickMethod::threshold_aic: {
      const auto c = first_threshold(p, o.hit_factor);
      if (!c) break;
      const auto k0 = static_cast<Index>(std::ceil(*c));
      const Index lo = std::max<Index>(0, k0 - samples_of(0.5 * o.aic_window_s, dt_s, 8));
      const Index hi = std::min(p.n, k0 + p.m + 1);
      if (hi - lo < 8) break;
      const WindowPick w = aic_onset(p, lo, hi);
      onset = static_cast<double>(w.onset) - 0.5;
      sharpness = w.sharpness;
      break;
    }
    case PickMethod::threshold:
      onset = first_threshold(p, o.threshold_factor);
      break;
    case PickMethod::sta_lta:
      if (auto k = first_sta_lta(p, dt_s, o)) onset = static_cast<double>(*k);
      break;
    case PickMethod::aic:
    case PickMethod::hinkley: {
      const auto k0 = coarse_onset(p, dt_s, o);
      if (!k0) break;
      const auto [lo, hi] = window_around(p, *k0, dt_s, o);
      if (hi - lo < 8) break;
      if (o.method == PickMethod::aic) {
        const WindowPick w = aic_onset(p, lo, hi);
        onset = static_cast<double>(w.onset) - 0.5;
        sharpness = w.sharpness;
      } else {
        onset = static_cast<double>(hinkley_onset(p, lo, hi)) - 0.5;
      }
      break;
    }
  }
  if (!onset) return {};
  const double q = snr_quality(p, std::max(0.0, *onset)) * sharpness;
  if (!(q > 0.0) || q < o.min_quality) return {};
  return {t0_s + *onset * dt_s, q};
}

std::vector<Arrival> pick_arrivals(const TraceSet& traces, const PickOptions& options) {
  const TraceSet channels = first_arrival_channels(traces);
  std::vector<Arrival> out(channels.traces.size());
  std::exception_ptr error;
  const Index n = static_cast<Index>(channels.traces.size());
#pragma omp parallel for schedule(dynamic)
  for (Index i = 0; i < n; ++i) {
    try {
      const Trace& t = channels.traces[i];
      try {
        const Pick pk = pick_arrival(t.samples, channels.t0_s, channels.dt_s, options, t.trigger_s);
        out[i] = Arrival{t.id, pk.arrival_s, pk.quality};
      } catch (const InputError& e) {
        throw InputError("trace '" + t.id + "'", e.what());  // which of the traces
      }
    } catch (...) {
#pragma omp critical(hvi_pick_error)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  return out;
}

ScreenedTrace screen_first_arrival(std::span<const double> x, double t0_s, double dt_s,
                                   const PickOptions& options, std::optional<double> trigger_s) {
  validate(x, dt_s, options);
  Prepared p = prepare(x, t0_s, dt_s, options, trigger_s);
  ScreenedTrace out;
  if (p.y.empty()) {
    out.samples.assign(x.begin(), x.end());
    return out;
  }
  if (!p.dead) {
    if (const auto r = screen(p, dt_s, options)) {
      out.start_s = t0_s + static_cast<double>(r->first) * dt_s;
      out.end_s = t0_s + static_cast<double>(r->second) * dt_s;
    }
  }
  out.samples = std::move(p.y);
  return out;
}

NoiseWindow noise_window(std::span<const double> x, double t0_s, double dt_s,
                         const PickOptions& options, std::optional<double> trigger_s) {
  validate(x, dt_s, options);
  const NoiseSpan w = find_noise_window(x, t0_s, dt_s, options, trigger_s);
  return {static_cast<std::size_t>(w.noise_end), static_cast<std::size_t>(w.search_from), w.source};
}

}  // namespace hvi::dsp
