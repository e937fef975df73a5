#include "locate/observations.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include <fmt/core.h>

#include "core/error.hpp"

namespace hvi::locate {

double arrival_sigma_s(double quality, const UncertaintyOptions& options) {
  if (!(quality > 0.0 && quality <= 1.0))
    throw InputError("quality", fmt::format("must be in (0, 1] for a live pick, got {}", quality));
  if (!(options.sigma_full_quality_s > 0.0) || !std::isfinite(options.sigma_full_quality_s))
    throw InputError("sigma_full_quality_s", "must be positive and finite");
  return std::min(options.sigma_full_quality_s / quality,
                  std::max(options.sigma_max_s, options.sigma_full_quality_s));
}

JoinResult join_observations(const std::vector<Sensor>& sensors,
                             const std::vector<Arrival>& arrivals,
                             const UncertaintyOptions& options, const std::string& sensors_where,
                             const std::string& arrivals_where) {
  if (sensors.empty()) throw InputError(sensors_where, "no sensors");
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const Sensor& s = sensors[i];
    if (s.id.empty()) throw InputError(sensors_where, "empty sensor id");
    if (!std::isfinite(s.y_m) || !std::isfinite(s.z_m))
      throw InputError(sensors_where, fmt::format("sensor '{}' has a non-finite position", s.id));
    if (!index.emplace(s.id, i).second)
      throw InputError(sensors_where, fmt::format("duplicate sensor id '{}'", s.id));
    for (std::size_t j = 0; j < i; ++j) {
      const double d = std::hypot(s.y_m - sensors[j].y_m, s.z_m - sensors[j].z_m);
      if (d < 1e-6)
        throw InputError(sensors_where,
                         fmt::format("sensors '{}' and '{}' coincide (distance {:.3g} m): a pair "
                                     "of coincident sensors carries no direction information",
                                     sensors[j].id, s.id, d));
    }
  }
  std::vector<const Arrival*> by_sensor(sensors.size(), nullptr);
  for (const Arrival& a : arrivals) {
    auto it = index.find(a.id);
    if (it == index.end())
      throw InputError(arrivals_where,
                       fmt::format("arrival id '{}' names no sensor in {}", a.id, sensors_where));
    if (by_sensor[it->second] != nullptr)
      throw InputError(arrivals_where, fmt::format("duplicate arrival for sensor '{}'", a.id));
    if (!std::isfinite(a.quality) || a.quality < 0.0 || a.quality > 1.0)
      throw InputError(arrivals_where,
                       fmt::format("sensor '{}': quality {} is outside [0, 1]", a.id, a.quality));
    if (a.arrival_s && !std::isfinite(*a.arrival_s))
      throw InputError(arrivals_where, fmt::format("sensor '{}': non-finite arrival time", a.id));
    by_sensor[it->second] = &a;
  }
  JoinResult out;
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const Arrival* a = by_sensor[i];
    if (a == nullptr || !a->arrival_s || a->quality <= 0.0) {
      out.dead.push_back(sensors[i].id);
      continue;
    }
    out.live.push_back({sensors[i].id, sensors[i].y_m, sensors[i].z_m, *a->arrival_s,
                        arrival_sigma_s(a->quality, options)});
  }
  return out;
}

}  // namespace hvi::locate
