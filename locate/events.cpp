#include "locate/events.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "core/error.hpp"

namespace hvi::locate {

std::vector<HitGroup> group_hits(const std::vector<HitTime>& hits, double window_s) {
  if (!(window_s > 0.0) || !std::isfinite(window_s))
    throw InputError("events", "the grouping window must be a positive time");
  for (const auto& h : hits)
    if (!std::isfinite(h.time_s)) throw InputError("events", "hit on " + h.id + " has no time");
  std::vector<std::size_t> order(hits.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return hits[a].time_s < hits[b].time_s; });
  std::vector<HitGroup> groups;
  std::set<std::string> channels;
  double opened = 0.0;
  for (const std::size_t i : order) {
    if (groups.empty() || hits[i].time_s - opened > window_s) {
      groups.push_back({{i}, 0});
      channels = {hits[i].id};
      opened = hits[i].time_s;
      continue;
    }
    if (channels.insert(hits[i].id).second)
      groups.back().hits.push_back(i);
    else
      ++groups.back().dropped;
  }
  return groups;
}

double max_sensor_distance_m(const std::vector<Sensor>& sensors) {
  double d = 0.0;
  for (std::size_t i = 0; i < sensors.size(); ++i)
    for (std::size_t j = i + 1; j < sensors.size(); ++j)
      d = std::max(d, std::hypot(sensors[i].y_m - sensors[j].y_m, sensors[i].z_m - sensors[j].z_m));
  return d;
}

}  // namespace hvi::locate
