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
#include <filesystem>

#include "par/comm.hpp"
#include "sim/hole.hpp"  // estimate_hole, for the callers that read summary.hole_*
#include "sim/interrupt.hpp"
#include "sim/scene.hpp"
#include "sim/summary.hpp"

namespace hvi::sim {

struct SimulateOptions {
  std::filesystem::path out_dir;  // empty: nothing is written (tests, studies)
  bool progress = true;           // progress line with ETA on a terminal
  int threads = 0;                // OpenMP threads (0: default)
  // false: summary.json is left to the caller, which extends the summary and
  // writes it once (`hvi run` adds the location). A run that ends in a
  // NumericalError still writes it, since the summary never reaches the
  // caller then.
  bool write_summary = true;
  // Polled once per step; when it becomes true the run stops, writes what it has
  // and reports interrupted. See InterruptGuard for SIGINT.
  const std::atomic<bool>* stop = nullptr;
  // Checkpoints (out_dir/checkpoint.h5, written atomically at a step's end, sim/checkpoint.hpp):
  // every checkpoint_interval_s of wall time when > 0, and always when `stop` ends the run.
  double checkpoint_interval_s = 0.0;
  // > 0: stop as `stop` would after this many steps in all (counting those before a restart):
  // a deterministic interruption, for tests and step-budgeted batch jobs.
  std::size_t stop_after_steps = 0;
  // Continue the run a checkpoint holds (the same scene; time.end_s may be later). The outputs
  // are those of the uninterrupted run, bit for bit, but for the timing figures; the snapshot
  // files written before the checkpoint must be in out_dir.
  std::filesystem::path restart;
  // The ranks of an MPI run (par/comm.hpp): every rank runs the whole model and shares its
  // passes; rank 0 alone writes (out_dir, the progress line) and all ranks stop at the same
  // step when any of them is asked to. cpu_s in the summary is the sum over the ranks.
  par::Comm comm;
};

// Runs the scene. A NumericalError from a solver ends the run: what was sampled
// is written, stop_reason names the failure, and the error is rethrown.
SimulationSummary simulate(const Scene& scene, const SimulateOptions& options = {});

}  // namespace hvi::sim
