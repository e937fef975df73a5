#pragma once
// The simulation driver behind `hvi simulate`: builds what the scene names (SPH
// near field, FE far field, their tie), advances it to time.end_s with the
// solvers' stable step, samples the scene's gauges at time.gauge_rate_hz and
// writes the results (DESIGN.md, `hvi simulate`).
//
// Gauges.
// - A sensor (y, z) records the in-plane surface strain tensor (eps_yy, eps_zz,
//   eps_yz; eps_yz the tensor component) on both faces ("top" = front face
//   x = -t/2, "bottom" = x = +t/2) and Eq. 15's strain along the direction from
//   the impact point: eps = eps_zz cos^2 th + eps_yy sin^2 th + 2 eps_yz sin th cos th,
//   th measured from the z axis. Inside the SPH region it is sampled by the
//   SPH near field (outermost particle layer, from the corrected displacement
//   gradient), elsewhere by the FE far field where the FE grid holds it;
//   otherwise it is "not covered" and has no trace (nothing is fabricated).
//   In a tied run the band within 2h of the SPH region's lateral edge is
//   driven by the FE (docs/tie.md), so gauges there (probes too) are sampled
//   from the FE; without the tie a sensor needs h of margin from the edge.
// - A probe (x, y, z) records pressure, density, velocity and the full stress
//   (SPH: kernel interpolation; FE: the element's linear-elastic stress).
// - With symmetry planes a gauge on the mirrored side is sampled at its mirror
//   image, with the mirrored components (v_n, the shear stresses/strains with one
//   index normal to the plane) negated.
// - Samples are taken at t_k = k / gauge_rate_hz, linearly interpolated between
//   the two solver steps around t_k.
// - arrival_s in summary.json: probes, the first half-maximum crossing of the
//   pressure (a shock-front marker; shock speed = distance / time between
//   probes); sensors, the first time |eps| (Eq. 15, either face) reaches 10% of
//   its maximum. A threshold pick only: the dsp module's pickers do better.
//
// Output files (all written atomically; an interruption writes what is
// complete, with "interrupted": true in summary.json):
//   summary.json  DESIGN.md keys plus extensions (see SimulationSummary::to_json)
//   gauges.h5     layout in docs/simulate.md
//   traces.csv    time_s,<id>.top,<id>.bottom,... (Eq. 15 strain, covered sensors)
//   sensors.csv   id,y_m,z_m of the covered sensors
//   snapshots/particles_NNNNN.h5 + particles.xdmf (SPH, every snapshot_interval_s)
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/types.hpp"
#include "sim/hole.hpp"
#include "sim/scene.hpp"

namespace hvi::sim {

struct SimulateOptions {
  std::filesystem::path out_dir;  // empty: nothing is written (tests, studies)
  bool progress = true;           // progress line with ETA on a terminal
  int threads = 0;                // OpenMP threads (0: default)
  // Polled once per step; when it becomes true the run stops, writes what it has
  // and reports interrupted. See InterruptGuard for SIGINT.
  const std::atomic<bool>* stop = nullptr;
};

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

struct GaugeSummary {
  std::string id;
  std::string kind;  // "probe" or "sensor"
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  bool covered = false;
  std::string source;
  double peak_pressure_pa = 0.0;
  double peak_compression = 0.0;  // mu = rho/rho0 - 1
  std::optional<double> arrival_s;
  double peak_strain = 0.0;  // sensors: max |Eq. 15 strain| over both faces
};

// Where the run spent its time: process CPU seconds (CLOCK_PROCESS_CPUTIME_ID,
// all threads), per component. A solver that is not built costs nothing and
// shows 0 exactly. In a coupled run (SPH tied to FE) the tie stepper advances
// both solvers in one call and times its own calls into each (tie::Coupled::
// sph_cpu_s, fe_cpu_s): sph and fe are then the solvers' shares of coupled, tie
// the rest (force transfer, driven-band kinematics), coupled = sph + fe + tie
// up to the clock's own cost.
struct ComponentTiming {
  std::optional<double> sph = 0.0;  // sph::Solver::advance
  std::optional<double> fe = 0.0;   // fe::Solver::advance
  double coupled = 0.0;             // tie::Coupled::advance (SPH + FE + tie)
  double tie = 0.0;                 // coupled runs: coupled minus the solvers' advance
  double setup = 0.0;               // building the solvers, the tie and the gauges
  double step_control = 0.0;        // stable time step, energy bookkeeping
  double gauges = 0.0;              // sampling and interpolating the gauges
  double hole = 0.0;                // hole estimate from the final particles
  double output = 0.0;              // snapshots, gauges.h5, CSVs, summary.json
  double total = 0.0;               // the whole simulate() call
};

struct SimulationSummary {
  std::string scene;
  std::string scene_file;
  std::vector<std::string> overrides;
  std::string scene_as_run_json;  // the deck after the overrides (Scene::as_run_json)
  std::vector<std::string> effects;
  // Degenerate setups the run went on with (summary.json "warnings", stderr),
  // e.g. a projectile too small for the particle spacing.
  std::vector<std::string> warnings;
  std::size_t steps = 0;
  double wall_s = 0.0;
  double cpu_s = 0.0;  // process CPU seconds of the whole call (timing.total)
  ComponentTiming timing;
  std::vector<std::string> solvers;  // the solvers built: "sph", "fe", "tie"
  std::size_t sph_steps = 0;         // steps the SPH solver took (0: none built)
  std::size_t fe_steps = 0;          // steps the FE solver took (0: none built)
  double end_time_s = 0.0;           // simulated time reached
  double energy_error = 0.0;
  std::size_t particles = 0;
  std::size_t elements = 0;
  double particle_steps_per_s = 0.0;
  double element_steps_per_s = 0.0;
  bool interrupted = false;
  std::string stop_reason;  // empty, "interrupted", or the NumericalError text
  // Impacts with an SPH near field: the plate's hole, from the final particles.
  bool perforated = false;
  std::optional<double> hole_diameter_m;
  std::optional<double> maiden_hole_diameter_m;
  double failed_fraction = 0.0;  // target particles with damage >= 1
  // When the projectile's surface meets the plate's front face (it starts one
  // SPH spacing away along its path): the source time a location should find.
  std::optional<double> first_contact_s;
  std::vector<GaugeSummary> gauges;

  // Full histories (also in gauges.h5).
  std::vector<double> time_s;
  std::vector<ProbeHistory> probes;
  std::vector<SensorHistory> sensors;
  TraceSet traces;  // <id>.top / <id>.bottom, Eq. 15 strain, covered sensors only

  nlohmann::json to_json() const;
};

// Runs the scene. A NumericalError from a solver ends the run: what was sampled
// is written, stop_reason names the failure, and the error is rethrown.
SimulationSummary simulate(const Scene& scene, const SimulateOptions& options = {});

// While alive, SIGINT (and SIGTERM) set stop() instead of killing the process;
// a second SIGINT restores the default action. One guard at a time.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  const std::atomic<bool>* flag() const;
  bool requested() const;
  // 128 + the signal that asked to stop (130 for SIGINT, 143 for SIGTERM), 0 if none.
  int exit_code() const;
};

}  // namespace hvi::sim
