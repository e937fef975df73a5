#include "sim/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <omp.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "core/archive.hpp"
#include "core/atomic_file.hpp"
#include "core/cpu_clock.hpp"
#include "core/error.hpp"
#include "core/h5.hpp"
#include "core/io.hpp"
#include "core/machine.hpp"
#include "core/progress.hpp"
#include "sim/checkpoint.hpp"
#include "sim/gauge_sampler.hpp"
#include "sim/hole.hpp"
#include "sim/hugoniot.hpp"
#include "sim/output/gauges_h5.hpp"
#include "sim/output/plate.hpp"
#include "sim/output/snapshots.hpp"
#include "sim/run_model.hpp"

namespace hvi::sim {

namespace {

// Linear interpolation of rows a (time ta) and b (time tb) at t.
void lerp_row(const std::vector<double>& a, const std::vector<double>& b, double ta, double tb,
              double t, std::vector<double>& out) {
  const double w = tb > ta ? std::clamp((t - ta) / (tb - ta), 0.0, 1.0) : 1.0;
  out.resize(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = (1.0 - w) * a[i] + w * b[i];
}

// All files but summary.json (written last, with the timing of these).
void write_outputs(const Scene& scene, const SimulationSummary& s,
                   const std::filesystem::path& dir) {
  output::write_gauges_h5(dir / "gauges.h5", {s.scene, scene.time.gauge_rate_hz, s.interrupted,
                                              s.time_s, s.probes, s.sensors});
  std::vector<Sensor> covered;
  for (const auto& q : s.sensors)
    if (q.source != "none") covered.push_back({q.id, q.y_m, q.z_m});
  io::write_sensors(dir / "sensors.csv", covered);
  io::write_traces_csv(dir / "traces.csv", s.traces);
}

}  // namespace

SimulationSummary simulate(const Scene& scene, const SimulateOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_now();
  SimulationSummary out;
  auto& timing = out.timing;
  const par::Comm& comm = options.comm;
  // Every rank holds the same state; rank 0 writes it.
  const bool writes = !options.out_dir.empty() && comm.rank() == 0;
  if (writes) io::ensure_directory(options.out_dir);

  const double setup0 = cpu_now();
  RunModel model(scene, options.threads, comm);
  out.ranks = comm.size();
  out.cpu = cpu_description();
  out.threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  GaugeSampler gauges(scene, model);
  timing.setup = cpu_now() - setup0;
  out.solvers = model.solvers();

  out.scene = scene.name;
  out.scene_file = scene.file.string();
  out.overrides = scene.overrides;
  out.scene_as_run_json = scene.as_run_json;
  // What the solvers report they run, not what the scene names (a test holds them equal).
  out.effects = model.effects();
  if (model.sph) out.particles = model.sph->size(), out.sph_simd = sph::simd_clone();
  if (model.fe) out.elements = model.fe->elements();
  if (model.sph && scene.projectile.velocity_m_s > 0.0) {
    const auto& pr = scene.projectile;
    const double r = pr.shape == Shape::sphere ? pr.diameter_m / 2 : pr.thickness_m / 2;
    const double c = std::cos(pr.angle_deg * std::numbers::pi / 180.0);
    out.first_contact_s =
        std::max(0.0, ((r + scene.resolution.sph_spacing_m) * c - r) / (pr.velocity_m_s * c));
  }
  if (model.sph && scene.projectile.shape == Shape::sphere) {
    out.maiden_hole_diameter_m = maiden_hole_diameter_m(
        scene.projectile.diameter_m, scene.target.thickness_m, scene.projectile.velocity_m_s);
    // A lattice sphere of few spacings carries the wrong mass (below one
    // spacing it is one whole particle): say so with the numbers.
    const auto& particles = model.sph->particles();
    double modelled = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (particles.material[i] == 0) modelled += particles.mass[i], ++count;
    const int copies = (scene.physics.symmetry_y ? 2 : 1) * (scene.physics.symmetry_z ? 2 : 1);
    modelled *= copies;
    const auto& pr = scene.projectile;
    const double dx = scene.resolution.sph_spacing_m;
    const double sphere =
        pr.material.density_kg_m3 * std::numbers::pi / 6.0 * std::pow(pr.diameter_m, 3);
    const double ratio = modelled / sphere;
    if (pr.diameter_m < 2.0 * dx || std::abs(ratio - 1.0) > 0.1)
      out.warnings.push_back(fmt::format(
          "the projectile ({:.3g} mm) spans {:.2g} particle spacings of {:.3g} mm: {} particle(s) "
          "of {:.3g} mg in all, {:.3g} x the sphere's {:.3g} mg; set resolution.sph_spacing_m "
          "below {:.3g} mm",
          pr.diameter_m * 1e3, pr.diameter_m / dx, dx * 1e3, count * copies, modelled * 1e6, ratio,
          sphere * 1e6, pr.diameter_m / 4.0 * 1e3));
  }

  // ParaView series: the particles (particles.xdmf) and the FE plate (plate.xdmf).
  std::unique_ptr<output::SnapshotSeries> snapshots;
  std::unique_ptr<output::PlateSeries> plate_snapshots;
  const bool snapshotting = writes && scene.time.snapshot_interval_s > 0.0;
  if (snapshotting) {
    CpuScope c(timing.output);
    if (model.sph) snapshots = std::make_unique<output::SnapshotSeries>(options.out_dir);
    if (model.fe) plate_snapshots = std::make_unique<output::PlateSeries>(options.out_dir);
  }
  // Every rank keeps the series' clock (the particles and the plate's nodes are gathered for a
  // snapshot on all of them, halo.hpp, fe/solver_share.cpp); rank 0 writes. The followers have
  // no output directory: rank 0's decision is theirs.
  unsigned series = !options.out_dir.empty() && scene.time.snapshot_interval_s > 0.0 ? 1u : 0u;
  if (!comm.serial()) series = comm.bit_or(comm.rank() == 0 ? series : 0u);
  const bool snapshot_series = series != 0u;
  double next_snapshot = 0.0;
  auto write_snapshots = [&](double time_s) {
    model.synchronize();
    model.synchronize_plate();
    CpuScope c(timing.output);
    if (snapshots) snapshots->write(model.sph->particles(), time_s);
    if (plate_snapshots) plate_snapshots->write(*model.fe, time_s);
    next_snapshot += scene.time.snapshot_interval_s;
  };

  const double end = scene.time.end_s;
  const double gauge_dt = 1.0 / scene.time.gauge_rate_hz;
  const std::size_t n_samples = static_cast<std::size_t>(std::floor(end / gauge_dt + 1e-9)) + 1;
  const std::size_t w = gauges.width();
  std::vector<double> rows;
  rows.reserve(n_samples * w);
  std::vector<double> cur(w), prev(w), row;
  std::size_t taken = 0;

  const double control0 = cpu_now();
  const auto check0 = model.energy_check();
  double e0 = check0.total_j;
  double e_scale0 = check0.scale_j;
  timing.step_control = cpu_now() - control0;
  double max_drift = 0.0;
  auto drift = [&] {
    CpuScope c(timing.step_control);
    const auto check = model.energy_check();
    const double scale = std::max(e_scale0, check.scale_j);
    return scale > 0.0 ? std::abs(check.total_j - e0) / scale : 0.0;
  };

  Progress progress(scene.name.empty() ? "simulate" : "simulate " + scene.name,
                    options.progress && comm.rank() == 0);
  double t = model.time();
  // The samples and the energy sums are collectives of their own (sph::Solver::sample, energy):
  // the particles need no gathering for them.
  auto sample = [&](double* row_out) {
    CpuScope c(timing.gauges);
    gauges.sample(model, row_out);
  };
  double cur_t = t;
  std::size_t steps = 0;
  // CPU and wall time of the run before the checkpoint it was restarted from.
  double prior_cpu = 0.0, prior_wall = 0.0;
  auto last_checkpoint = std::chrono::steady_clock::now();
  // run_cpu_s: this run's CPU so far, summed over the ranks (a collective: every rank computes
  // it at the same step, rank 0 writes).
  auto save_checkpoint = [&](double run_cpu_s) {
    CpuScope c(timing.output);
    io::Archive a;
    stamp(a, scene);
    model.save_state(a);
    a.put("run/steps", static_cast<double>(steps));
    a.put("run/taken", static_cast<double>(taken));
    a.put("run/rows", rows);
    a.put("run/time_s", out.time_s);
    a.put("run/cur", cur);
    a.put("run/prev", prev);
    a.put("run/cur_t", cur_t);
    a.put("run/max_drift", max_drift);
    a.put("run/e0", e0);
    a.put("run/e_scale0", e_scale0);
    a.put("run/next_snapshot", next_snapshot);
    if (snapshots) a.put("run/particle_snapshots", snapshots->times());
    if (plate_snapshots) a.put("run/plate_snapshots", plate_snapshots->times());
    a.put("run/cpu_s", prior_cpu + run_cpu_s);
    a.put("run/wall_s",
          prior_wall +
              std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
    io::write_archive_h5(options.out_dir / kCheckpointFile, a);
    out.checkpoint = kCheckpointFile;
    last_checkpoint = std::chrono::steady_clock::now();
  };
  if (!options.restart.empty()) {
    const io::Archive a = io::read_archive_h5(options.restart);
    check_scene(a, scene);
    model.load_state(a);
    t = model.time();
    steps = a.count("run/steps");
    taken = a.count("run/taken");
    if (taken > n_samples)
      throw InputError(a.where, fmt::format("holds {} gauge samples; time.end_s = {:g} s has room "
                                            "for {} only",
                                            taken, end, n_samples));
    rows = a.get("run/rows", taken * w);
    rows.reserve(n_samples * w);
    out.time_s = a.get("run/time_s", taken);
    cur = a.get("run/cur", w);
    prev = a.get("run/prev", w);
    cur_t = a.scalar("run/cur_t");
    max_drift = a.scalar("run/max_drift");
    e0 = a.scalar("run/e0");
    e_scale0 = a.scalar("run/e_scale0");
    next_snapshot = a.scalar("run/next_snapshot");
    prior_cpu = a.scalar("run/cpu_s");
    prior_wall = a.scalar("run/wall_s");
    // The snapshots before the checkpoint are this run's outputs too: they must be in out_dir,
    // and are touched so that the output directory's list keeps them (core/output_dir.hpp).
    auto adopt = [&](const std::filesystem::path& rel) {
      const auto path = options.out_dir / rel;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec))
        throw InputError(a.where, fmt::format("{} of the run before the checkpoint is not in {} "
                                              "(restart into the directory it was written in)",
                                              rel.string(), options.out_dir.string()));
      std::filesystem::last_write_time(path, std::filesystem::file_time_type::clock::now(), ec);
    };
    if (snapshots && a.values.count("run/particle_snapshots")) {
      const auto times = a.values.at("run/particle_snapshots");
      snapshots->restore(times, model.sph->size());
      for (std::size_t k = 0; k < times.size(); ++k)
        adopt(fmt::format("snapshots/particles_{:05d}.h5", k));
      if (!times.empty()) adopt("particles.xdmf");
    }
    if (plate_snapshots && a.values.count("run/plate_snapshots")) {
      const auto times = a.values.at("run/plate_snapshots");
      plate_snapshots->restore(*model.fe, times);
      for (std::size_t k = 0; k < times.size(); ++k)
        adopt(fmt::format("snapshots/plate_{:05d}.h5", k));
      if (!times.empty()) adopt("plate.xdmf"), adopt("snapshots/plate_mesh.h5");
    }
    out.restarted_from = options.restart.string();
  } else {
    sample(cur.data());
    // First sample at t = 0.
    while (taken < n_samples && static_cast<double>(taken) * gauge_dt <= t + 1e-15) {
      rows.insert(rows.end(), cur.begin(), cur.end());
      out.time_s.push_back(static_cast<double>(taken) * gauge_dt);
      ++taken;
    }
    if (snapshot_series) write_snapshots(t);
  }

  const auto loop0 = std::chrono::steady_clock::now();
  // Sub-cycled, the SPH takes several steps per driver step: each rate counts its own solver's.
  const std::size_t sph_steps0 = model.sph ? model.sph->steps() : 0;
  const std::size_t fe_steps0 = model.fe ? model.fe->steps() : 0;
  std::optional<std::string> failure;
  while (t < end * (1.0 - 1e-12)) {
    // A signal may reach the ranks at different steps: they stop together at the first step
    // any of them saw it. A checkpoint falls due by rank 0's clock; all ranks learn it in the
    // same reduction (one small one per step), so that they sum their CPU time for it together.
    const bool signalled = options.stop && options.stop->load();
    const bool due =
        options.checkpoint_interval_s > 0.0 && writes &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >=
            options.checkpoint_interval_s;
    const unsigned flags = comm.bit_or((signalled ? 1u : 0u) | (due ? 2u : 0u));
    const bool stop_here =
        (flags & 1u) != 0u || (options.stop_after_steps > 0 && steps >= options.stop_after_steps);
    if (stop_here || (flags & 2u) != 0u) {
      const double run_cpu_s = comm.sum(cpu_now() - cpu0);
      model.synchronize(true);
      if (writes) save_checkpoint(run_cpu_s);
    }
    if (stop_here) {
      out.interrupted = true;
      out.stop_reason = "interrupted";
      break;
    }
    double dt = 0.0;
    {
      CpuScope c(timing.step_control);
      dt = std::min(model.stable_dt(), end - t);
    }
    if (!(dt > 0.0) || !std::isfinite(dt)) {
      failure = fmt::format("step {}: the stable time step is {} at t = {:.6g} s", steps, dt, t);
      break;
    }
    const double t_next_gauge = static_cast<double>(taken) * gauge_dt;
    const bool crosses = taken < n_samples && t_next_gauge <= t + dt;
    if (crosses && cur_t != t) {
      sample(cur.data());
      cur_t = t;
    }
    try {
      model.advance(dt);
    } catch (const NumericalError& e) {
      failure = e.what();
      break;
    }
    ++steps;
    const double t_new = model.time();
    if (crosses) {
      std::swap(prev, cur);
      sample(cur.data());
      cur_t = t_new;
      while (taken < n_samples && static_cast<double>(taken) * gauge_dt <= t_new + 1e-15) {
        const double tg = static_cast<double>(taken) * gauge_dt;
        lerp_row(prev, cur, t, t_new, tg, row);
        rows.insert(rows.end(), row.begin(), row.end());
        out.time_s.push_back(tg);
        ++taken;
      }
      max_drift = std::max(max_drift, drift());
    }
    t = t_new;
    if (snapshot_series && t >= next_snapshot - 1e-15) write_snapshots(t);
    progress.update(t / end,
                    fmt::format("step {}  t {:.3g} us  dt {:.3g} ns", steps, t * 1e6, dt * 1e9));
  }
  progress.finish();
  model.synchronize();
  const double loop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - loop0).count();

  out.steps = steps;
  out.end_time_s = t;
  out.energy_error = std::max(max_drift, drift());
  if (loop_s > 0.0) {
    const std::size_t sph_steps = model.sph ? model.sph->steps() - sph_steps0 : 0;
    const std::size_t fe_steps = model.fe ? model.fe->steps() - fe_steps0 : 0;
    out.particle_steps_per_s = static_cast<double>(out.particles * sph_steps) / loop_s;
    out.element_steps_per_s = static_cast<double>(out.elements * fe_steps) / loop_s;
  }
  if (failure) out.stop_reason = *failure;
  {
    CpuScope c(timing.gauges);
    fill_histories(scene, gauges, rows, taken, out);
  }
  out.traces.t0_s = 0.0;
  out.traces.dt_s = gauge_dt;
  if (model.sph) {
    const auto& p = model.sph->particles();
    std::size_t target = 0, failed = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.material[i] == 1) {
        ++target;
        if (p.damage[i] >= 1.0) ++failed;
      }
    out.failed_fraction = target ? static_cast<double>(failed) / static_cast<double>(target) : 0.0;
    const auto budget = model.sph->energy();
    out.energy_floor_j = budget.floor_j;
    out.energy_floor_events = budget.floor_events;
    if (scene.projectile.shape == Shape::sphere && !scene.physics.lateral_periodic) {
      CpuScope c(timing.hole);
      const auto hole = estimate_hole(scene, *model.sph);
      out.perforated = hole.perforated;
      if (hole.perforated) out.hole_diameter_m = hole.diameter_m;
    }
  }
  out.sph_steps = model.sph ? model.sph->steps() : 0;
  out.fe_steps = model.fe ? model.fe->steps() : 0;
  if (model.tie) {
    // The stepper times its own calls into each solver; the rest of coupled is the tie.
    timing.sph = model.tie->sph_cpu_s();
    timing.fe = model.tie->fe_cpu_s();
    timing.tie = model.tie->tie_cpu_s();
  } else {
    timing.sph = model.sph_cpu_s;
    timing.fe = model.fe_cpu_s;
  }
  timing.coupled = model.coupled_cpu_s;
  if (writes) {
    // Everything but summary.json itself, which carries the figures.
    CpuScope c(timing.output);
    write_outputs(scene, out, options.out_dir);
  }
  out.wall_s =
      prior_wall + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  timing.total = cpu_now() - cpu0;
  if (!comm.serial()) {
    const par::Traffic traffic = comm.traffic();  // before the sums below add theirs
    SimulationSummary::Exchange ex;
    ex.bytes = comm.sum(static_cast<double>(traffic.bytes_received));
    const std::size_t run_steps = model.sph  ? model.sph->steps() - sph_steps0
                                  : model.fe ? model.fe->steps() - fe_steps0
                                             : 0;
    if (run_steps > 0) ex.bytes_per_step = ex.bytes / static_cast<double>(run_steps);
    if (model.sph && model.sph->distributed()) {
      if (run_steps > 0)
        ex.halo_particles_per_step = comm.sum(static_cast<double>(model.sph->halo_records_sent())) /
                                     static_cast<double>(run_steps);
      ex.sph_tiles_m = model.sph->halo_tiles_m();
      ex.sph_recuts = static_cast<double>(model.sph->halo_recuts());
    }
    ex.seconds_rank0 = traffic.seconds, ex.calls_rank0 = traffic.calls;
    ex.seconds_by_rank.assign(static_cast<std::size_t>(comm.size()), 0.0);
    ex.seconds_by_rank[static_cast<std::size_t>(comm.rank())] = traffic.seconds;
    comm.sum_in_place(ex.seconds_by_rank);  // one non-zero term each: exact
    out.exchange = ex;
  }
  out.cpu_s = prior_cpu + comm.sum(timing.total);
  // A caller that extends the summary writes it once itself, unless the run
  // failed: the summary then never reaches the caller (SimulateOptions).
  if (writes && (options.write_summary || failure))
    io::write_json(options.out_dir / "summary.json", out.to_json());
  if (failure) throw NumericalError(*failure);
  return out;
}

}  // namespace hvi::sim
