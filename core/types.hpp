#pragma once
// Value types that cross module boundaries: sensors, traces, arrivals.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace hvi {

// A sensor (PZT wafer or simulated gauge) at an in-plane position on the plate.
struct Sensor {
  std::string id;
  double y_m = 0.0;
  double z_m = 0.0;
};

// One channel of a uniformly sampled record.
struct Trace {
  std::string id;
  std::vector<double> samples;
  // Absolute time of the hardware trigger, when the file states it (a Vallen
  // record's Pretrigger): the samples before it hold noise only.
  std::optional<double> trigger_s;
};

// One channel on its own time base, t_k = t0_s + k dt_s: an acquisition
// system's transient record. dsp::assemble_records puts several on one grid.
struct Record {
  std::string id;
  double t0_s = 0.0;
  double dt_s = 0.0;
  std::optional<double> trigger_s;
  std::vector<double> samples;
};

// Channels sharing one time base: t_k = t0_s + k * dt_s.
struct TraceSet {
  double t0_s = 0.0;
  double dt_s = 0.0;
  std::vector<Trace> traces;

  std::size_t samples() const { return traces.empty() ? 0 : traces.front().samples.size(); }
  double sample_rate_hz() const { return 1.0 / dt_s; }
  double time(std::size_t k) const { return t0_s + static_cast<double>(k) * dt_s; }
  const Trace* find(const std::string& id) const {
    for (const auto& t : traces)
      if (t.id == id) return &t;
    return nullptr;
  }
};

// A first-arrival pick. A channel with no usable onset has no time and quality 0.
struct Arrival {
  std::string id;
  std::optional<double> arrival_s;
  double quality = 0.0;  // in [0, 1]
};

}  // namespace hvi
