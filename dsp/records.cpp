#include "dsp/records.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace hvi::dsp {

namespace {

constexpr int kHalfTaps = 16;
constexpr double kKaiserBeta = 8.6;

struct Channel {
  std::string id;
  double start_s = 0.0;
  std::optional<double> trigger_s;
  std::vector<double> samples;
};

void validate(const Record& r, double dt) {
  if (r.samples.empty()) throw InputError(r.id, "record holds no samples");
  if (!(r.dt_s > 0.0) || !std::isfinite(r.dt_s) || !std::isfinite(r.t0_s))
    throw InputError(r.id, "record needs a positive sample interval and a finite start time");
  if (std::abs(r.dt_s - dt) > 1e-6 * dt)
    throw InputError(r.id, fmt::format("sample rate {:.6g} Hz differs from {:.6g} Hz of the "
                                       "other records",
                                       1.0 / r.dt_s, 1.0 / dt));
  for (std::size_t k = 0; k < r.samples.size(); ++k)
    if (!std::isfinite(r.samples[k]))
      throw InputError(r.id, fmt::format("sample {} is not a finite number", k));
}

}  // namespace

std::vector<double> fractional_shift(const std::vector<double>& x, double f) {
  if (!(std::abs(f) <= 1.0)) throw InputError("fractional_shift", "needs |f| <= 1");
  std::array<double, 2 * kHalfTaps> h{};
  double sum = 0.0;
  const double i0_beta = std::cyl_bessel_i(0.0, kKaiserBeta);
  for (int j = -kHalfTaps + 1; j <= kHalfTaps; ++j) {
    const double tau = static_cast<double>(j) - f;
    const double r = tau / (kHalfTaps + 1.0);
    const double w = std::abs(r) < 1.0
                         ? std::cyl_bessel_i(0.0, kKaiserBeta * std::sqrt(1.0 - r * r)) / i0_beta
                         : 0.0;
    const double s =
        std::abs(tau) < 1e-12 ? 1.0 : std::sin(std::numbers::pi * tau) / (std::numbers::pi * tau);
    h[static_cast<std::size_t>(j + kHalfTaps - 1)] = s * w;
    sum += s * w;
  }
  for (auto& v : h) v /= sum;
  const auto n = static_cast<std::ptrdiff_t>(x.size());
  std::vector<double> y(x.size(), 0.0);
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    double acc = 0.0;
    if (k >= kHalfTaps && k + kHalfTaps < n) {
      for (int j = -kHalfTaps + 1; j <= kHalfTaps; ++j)
        acc += h[static_cast<std::size_t>(j + kHalfTaps - 1)] * x[k + j];
    } else {
      for (int j = -kHalfTaps + 1; j <= kHalfTaps; ++j)
        acc += h[static_cast<std::size_t>(j + kHalfTaps - 1)] *
               x[std::clamp<std::ptrdiff_t>(k + j, 0, n - 1)];
    }
    y[k] = acc;
  }
  return y;
}

TraceSet assemble_records(const std::vector<Record>& records) {
  if (records.empty()) throw InputError("records", "no records");
  const double dt = records.front().dt_s;
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InputError(records.front().id, "record needs a positive sample interval");
  for (const auto& r : records) validate(r, dt);

  // Group pieces by channel (first-appearance order), then join each in time order.
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Record*>> pieces;
  for (const auto& r : records) {
    if (!pieces.count(r.id)) order.push_back(r.id);
    pieces[r.id].push_back(&r);
  }
  std::vector<Channel> channels;
  for (const auto& id : order) {
    auto& list = pieces[id];
    std::stable_sort(list.begin(), list.end(),
                     [](const Record* a, const Record* b) { return a->t0_s < b->t0_s; });
    Channel c{id, list.front()->t0_s, list.front()->trigger_s, list.front()->samples};
    for (std::size_t i = 1; i < list.size(); ++i) {
      const double end = c.start_s + static_cast<double>(c.samples.size()) * dt;
      const double gap = list[i]->t0_s - end;
      if (std::abs(gap) > 0.25 * dt)
        throw InputError(
            id, fmt::format("records are not one continuous stream: {} {:.6g} s at t = {:.9g} s "
                            "(select the records of one event with --trai)",
                            gap > 0 ? "a gap of" : "an overlap of", std::abs(gap), end));
      c.samples.insert(c.samples.end(), list[i]->samples.begin(), list[i]->samples.end());
    }
    channels.push_back(std::move(c));
  }

  double t0 = channels.front().start_s, t_end = std::numeric_limits<double>::infinity();
  const Channel* latest = &channels.front();
  const Channel* earliest_end = &channels.front();
  for (const auto& c : channels) {
    if (c.start_s > t0) {
      t0 = c.start_s;
      latest = &c;
    }
    const double end = c.start_s + static_cast<double>(c.samples.size() - 1) * dt;
    if (end < t_end) {
      t_end = end;
      earliest_end = &c;
    }
  }
  const double span = (t_end - t0) / dt;
  if (!(span >= 1.0))
    throw InputError(latest->id,
                     fmt::format("records of {} and {} do not overlap in time (select the records "
                                 "of one event with --trai)",
                                 latest->id, earliest_end->id));

  TraceSet set;
  set.t0_s = t0;
  set.dt_s = dt;
  const auto n = static_cast<std::size_t>(std::floor(span + 1e-6)) + 1;
  for (auto& c : channels) {
    const double offset =
        (t0 - c.start_s) / dt;  // >= 0: grid sample k is channel sample k + offset
    double whole = std::floor(offset + 1e-6);
    double frac = offset - whole;
    if (frac < 1e-6) frac = 0.0;
    Trace t{c.id, {}, std::nullopt};
    const std::vector<double> shifted =
        frac == 0.0 ? std::vector<double>{} : fractional_shift(c.samples, frac);
    const std::vector<double>& src = frac == 0.0 ? c.samples : shifted;
    const auto first = static_cast<std::size_t>(whole);
    t.samples.assign(src.begin() + static_cast<std::ptrdiff_t>(first),
                     src.begin() + static_cast<std::ptrdiff_t>(std::min(first + n, src.size())));
    t.samples.resize(n, t.samples.empty() ? 0.0 : t.samples.back());
    if (c.trigger_s && *c.trigger_s >= t0 && *c.trigger_s <= t_end) t.trigger_s = c.trigger_s;
    set.traces.push_back(std::move(t));
  }
  return set;
}

}  // namespace hvi::dsp
