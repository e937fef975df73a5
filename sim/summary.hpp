#pragma once
// What a simulation reports: summary.json's content (DESIGN.md keys plus
// extensions) and the full gauge histories behind gauges.h5 and traces.csv.
// Why apart from the driver: the summary is a value that commands extend
// (`hvi run` adds the location) and bindings convert; they need its shape and
// to_json(), not how a run is stepped.
//
// Contract: to_json() gives the keys of summary.json in their order; keys are
// added, never renamed (docs/DESIGN.md). The histories are not in the JSON.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/types.hpp"
#include "sim/gauge_record.hpp"

namespace hvi::sim {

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
  double cpu_s = 0.0;  // process CPU seconds of the whole call, summed over the ranks
  int ranks = 1;       // MPI processes (par/comm.hpp)
  int threads = 1;     // OpenMP threads per rank
  // Several ranks only: what they exchanged in this process's part of the run (par::Traffic):
  // bytes received, summed over the ranks, per solver step (SPH steps where there is an SPH,
  // else FE steps), and rank 0's calls and wall seconds in them (transfers and waits).
  struct Exchange {
    double bytes = 0.0;
    double bytes_per_step = 0.0;
    double seconds_rank0 = 0.0;
    std::uint64_t calls_rank0 = 0;
    // Every rank's wall seconds in them, in rank order: where the waits are (the imbalance).
    std::vector<double> seconds_by_rank;
    // Distributed SPH particles (sim/sph/halo.hpp): the particle records the ranks sent each
    // other per SPH step, summed over the ranks (the halo and the particles changing rank).
    std::optional<double> halo_particles_per_step;
    // And each rank's tile at the end ({y0, y1, z0, z1} in m) and how often the steps re-cut
    // the tiles.
    std::vector<std::array<double, 4>> sph_tiles_m;
    std::optional<double> sph_recuts;
  };
  std::optional<Exchange> exchange;
  std::string cpu;       // the machine (core/machine.hpp): CPU times compare on the same one
  std::string sph_simd;  // the SPH pair pass's clone (sph::simd_clone); empty without SPH
  ComponentTiming timing;
  std::vector<std::string> solvers;  // the solvers built: "sph", "fe", "tie"
  std::size_t sph_steps = 0;         // steps the SPH solver took (0: none built)
  std::size_t fe_steps = 0;          // steps the FE solver took (0: none built)
  double end_time_s = 0.0;           // simulated time reached
  double energy_error = 0.0;
  // SPH internal energy the floor added (sim/models/thermal.hpp; energy_error does not count
  // it as drift) and the particle updates it raised.
  double energy_floor_j = 0.0;
  std::size_t energy_floor_events = 0;
  std::size_t particles = 0;
  std::size_t elements = 0;
  double particle_steps_per_s = 0.0;
  double element_steps_per_s = 0.0;
  bool interrupted = false;
  std::string stop_reason;  // empty, "interrupted", or the NumericalError text
  // The checkpoint this run wrote last (relative to the output directory) and the one it was
  // restarted from; empty when none.
  std::string checkpoint;
  std::string restarted_from;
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

}  // namespace hvi::sim
