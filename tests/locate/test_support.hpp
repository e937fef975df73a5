#pragma once
// Shared synthetic set-ups for the locate tests: layouts and exact/noisy arrivals.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "core/types.hpp"
#include "locate/observations.hpp"

namespace hvi::locate::testing {

constexpr double kSpeed = 5300.0;
constexpr double kT0 = 3e-6;

// Paper Figure 11: (y, z) = (0, 150), (-127, 127), (-120, 0), (180, 0) mm.
inline std::vector<Sensor> paper_sensors() {
  return {{"P1", 0.0, 0.150}, {"P2", -0.127, 0.127}, {"P3", -0.120, 0.0}, {"P4", 0.180, 0.0}};
}

inline std::vector<Sensor> ring_sensors(int n, double radius_m, double phase = 0.3) {
  std::vector<Sensor> s;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n + phase;
    s.push_back({fmt::format("s{}", i), radius_m * std::cos(a), radius_m * std::sin(a)});
  }
  return s;
}

inline std::vector<Arrival> exact_arrivals(const std::vector<Sensor>& sensors, double y, double z,
                                           double v = kSpeed, double t0 = kT0) {
  std::vector<Arrival> a;
  for (const auto& s : sensors) a.push_back({s.id, t0 + std::hypot(y - s.y_m, z - s.z_m) / v, 1.0});
  return a;
}

inline std::vector<Arrival> noisy_arrivals(const std::vector<Sensor>& sensors, double y, double z,
                                           double sigma_s, std::mt19937_64& rng,
                                           double v = kSpeed) {
  std::normal_distribution<double> n(0.0, sigma_s);
  auto a = exact_arrivals(sensors, y, z, v);
  for (auto& x : a) *x.arrival_s += n(rng);
  return a;
}

inline std::vector<Observation> to_observations(const std::vector<Sensor>& sensors,
                                                const std::vector<Arrival>& arrivals,
                                                double sigma_s) {
  std::vector<Observation> o;
  for (std::size_t i = 0; i < sensors.size(); ++i)
    o.push_back({sensors[i].id, sensors[i].y_m, sensors[i].z_m, *arrivals[i].arrival_s, sigma_s});
  return o;
}

}  // namespace hvi::locate::testing
