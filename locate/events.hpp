#pragma once
// Hits into events: which hardware hits belong to one source.
//
// WHY: an AE test records thousands of hits; a location needs the first hit of
// one wave on each sensor. The standard rule (Vallen's "first hit" event
// builder, ASTM E1932-style location) groups by time: a wave cannot take longer
// between two sensors than their distance over the slowest speed.
//
// Contract: hits sorted by time (ties by input order). A hit that belongs to no
// open event opens one; a later hit joins it while its time is within
// `window_s` of the opening hit and its channel is not yet in the event (each
// channel once: a second hit on a channel is the same wave's coda or a
// reflection, and is dropped, counted in `dropped`). window_s = the largest
// sensor distance / the slowest speed (max_sensor_distance_m()).
#include <cstddef>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace hvi::locate {

struct HitTime {
  std::string id;  // sensor id
  double time_s = 0.0;
};

struct HitGroup {
  std::vector<std::size_t> hits;  // indices into the input, in time order
  std::size_t dropped = 0;        // repeated channels inside the window
};

// InputError for a non-finite time or a non-positive/non-finite window.
std::vector<HitGroup> group_hits(const std::vector<HitTime>& hits, double window_s);

double max_sensor_distance_m(const std::vector<Sensor>& sensors);

}  // namespace hvi::locate
