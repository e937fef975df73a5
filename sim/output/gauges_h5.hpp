#pragma once
// gauges.h5: every gauge history of a run in one file, readable by h5py
// without the toolkit (layout in docs/simulate.md):
//   /time_s                          float64 [N]
//   /probes/<id>/pressure_pa         float64 [N]
//   /probes/<id>/density_kg_m3       float64 [N]
//   /probes/<id>/velocity_m_s        float64 [N, 3]   (vx, vy, vz)
//   /probes/<id>/stress_pa           float64 [N, 6]   (xx, yy, zz, xy, xz, yz), tension +
//   /sensors/<id>/{top,bottom}/{eps_yy,eps_zz,eps_yz,eps_path}  float64 [N]
// Attributes: on / scene, gauge_rate_hz, interrupted (0/1); on each gauge group
// x_m (probes), y_m, z_m, source ("sph", "fe" or "none"). A gauge that is not
// covered has its group and attributes but no datasets.
#include <filesystem>
#include <span>
#include <string>

#include "sim/gauge_record.hpp"

namespace hvi::sim::output {

// What gauges.h5 holds, borrowed from the run's summary for the call.
struct GaugesFile {
  const std::string& scene;
  double gauge_rate_hz = 0.0;
  bool interrupted = false;
  std::span<const double> time_s;
  std::span<const ProbeHistory> probes;
  std::span<const SensorHistory> sensors;
};

void write_gauges_h5(const std::filesystem::path& path, const GaugesFile& gauges);

}  // namespace hvi::sim::output
