#pragma once
// One gauge's history as a run records it, at the gauge times t_k = k /
// time.gauge_rate_hz (the run's SimulationSummary::time_s). Why a header of
// its own: the writers of gauges.h5 (sim/output/) and the driver that fills
// the histories (sim/simulate.hpp) both need these types, and output is the
// lower layer: it must not include the driver.
//
// Contract: a gauge that is not covered (source "none") has empty vectors;
// a covered one has one entry per gauge time in every vector.
#include <array>
#include <string>
#include <vector>

namespace hvi::sim {

// Histories of one probe, at the gauge times.
struct ProbeHistory {
  std::string id;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  std::string source;  // "sph", "fe" or "none" (not covered)
  std::vector<double> pressure_pa, density_kg_m3;
  std::vector<double> vx_m_s, vy_m_s, vz_m_s;
  std::vector<std::array<double, 6>> stress_pa;  // xx,yy,zz,xy,xz,yz, tension positive
};

struct FaceStrain {
  std::vector<double> eps_yy, eps_zz, eps_yz, eps_path;  // eps_path: Eq. 15
};

struct SensorHistory {
  std::string id;
  double y_m = 0.0, z_m = 0.0;
  std::string source;  // "fe", "sph" or "none"
  FaceStrain top, bottom;
};

}  // namespace hvi::sim
