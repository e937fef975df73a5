#pragma once
// Sampling the scene's gauges from the running solvers (the gauge rules are
// in sim/simulate.hpp). Why a unit of its own: which solver covers a gauge,
// how a mirrored gauge maps to the modelled half and how a strain or stress
// is read from particles or elements is decided once, at construction; the
// stepping loop only asks for rows.
//
// Contract: a row is width() doubles, the probes first (kProbeWidth each: p,
// rho, vx, vy, vz, sxx, syy, szz, sxy, sxz, syz) then the sensors
// (kSensorWidth each: top eps_yy, eps_zz, eps_yz, eps_path, then bottom). A
// gauge no solver covers reads 0 and is reported with source "none".
// fill_histories() turns the rows taken at the gauge times into the
// summary's histories, peaks and arrivals.
#include <cstddef>
#include <vector>

#include "sim/run_model.hpp"
#include "sim/summary.hpp"

namespace hvi::sim {

inline constexpr std::size_t kProbeWidth = 11;  // p, rho, vx, vy, vz, s[6]
inline constexpr std::size_t kSensorWidth = 8;  // top: yy zz yz path, bottom: yy zz yz path

// A gauge's point in the modelled part (symmetry: y >= impact.y, z >= impact.z)
// and whether it was mirrored to get there.
struct Mapped {
  double y = 0.0, z = 0.0;
  bool flip_y = false, flip_z = false;
};

enum class Source { none, sph, fe };
const char* source_name(Source s);

struct ProbeSlot {
  ProbeSpec spec;
  Mapped at;
  Source source = Source::none;
  // FE: the elements it is read from (on a face, edge or node, the mean of
  // those meeting there: fe::ProbeHandle).
  fe::ProbeHandle fe_cells;
  // follow = "material": the SPH particle whose kernel neighbourhood is read,
  // the one nearest the probe point at t = 0.
  std::size_t particle = 0;
};

struct SensorSlot {
  SensorSpec spec;
  Mapped at;
  Source source = Source::none;
  // FE: the faces meeting at the gauge (on an element edge or node, the mean of
  // the elements there: fe::GaugeHandle).
  fe::GaugeHandle top, bottom;
};

class GaugeSampler {
 public:
  GaugeSampler(const Scene& s, RunModel& m);

  std::size_t width() const {
    return probes_.size() * kProbeWidth + sensors_.size() * kSensorWidth;
  }
  const std::vector<ProbeSlot>& probes() const { return probes_; }
  const std::vector<SensorSlot>& sensors() const { return sensors_; }

  // One row of width() doubles at the model's current state.
  void sample(const RunModel& m, double* out) const;

 private:
  void sample_fe_probe(const fe::Solver& fe, const ProbeSlot& p, double* out) const;

  const Scene& scene_;
  std::vector<ProbeSlot> probes_;
  std::vector<SensorSlot> sensors_;
  // The SPH's points, sampled at once (sph::Solver::sample: one collective a row on several
  // ranks): each SPH probe's, then each SPH sensor's top and bottom.
  std::vector<sph::SamplePoint> sph_points_;
};

// rows: n rows of gauges.width() doubles at out.time_s[0..n). Appends to
// out.probes, out.sensors, out.gauges and out.traces.
void fill_histories(const Scene& scene, const GaugeSampler& gauges, const std::vector<double>& rows,
                    std::size_t n, SimulationSummary& out);

}  // namespace hvi::sim
