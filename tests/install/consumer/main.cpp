// Uses three installed hvi libraries as an outside project would: the jump conditions of an
// aluminium-on-aluminium impact (sim), a location from four arrivals (locate) and the S0
// low-frequency plate speed (dsp). Prints one line each and exits 0 if they are sane.
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/material.hpp"
#include "dsp/dispersion.hpp"
#include "locate/locator.hpp"
#include "sim/hugoniot.hpp"

int main() {
  const hvi::Material al = hvi::load_material("al2024");
  const hvi::sim::PlanarImpact impact = hvi::sim::planar_impact(al, al, 4000.0);
  std::printf("planar impact at 4 km/s: %.1f GPa\n", impact.target.pressure_pa / 1e9);

  const std::vector<hvi::Sensor> sensors = {
      {"a", 0.0, 0.0}, {"b", 0.4, 0.0}, {"c", 0.4, 0.4}, {"d", 0.0, 0.4}};
  const double speed = 5000.0, y = 0.13, z = 0.29;
  std::vector<hvi::Arrival> arrivals;
  for (const hvi::Sensor& s : sensors)
    arrivals.push_back({s.id, std::hypot(s.y_m - y, s.z_m - z) / speed, 1.0});
  hvi::locate::Options options;
  options.speed_m_s = speed;
  const hvi::locate::Summary located = hvi::locate::locate(sensors, arrivals, options);
  const double error = std::hypot(located.y_m - y, located.z_m - z);
  std::printf("located (%.4f, %.4f) m, %.2g m from the source\n", located.y_m, located.z_m,
              error);
  const double plate = hvi::dsp::plate_speed(6350.0, 3130.0);
  std::printf("plate (S0 low-frequency) speed: %.0f m/s\n", plate);
  return impact.target.pressure_pa > 1e10 && error < 1e-3 && plate > 5000 && plate < 5600 ? 0 : 1;
}
