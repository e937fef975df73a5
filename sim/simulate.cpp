#include "sim/simulate.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/progress.hpp"
#include "sim/cpu_clock.hpp"
#include "sim/fe/solver.hpp"
#include "sim/hugoniot.hpp"
#include "sim/output/gauges_h5.hpp"
#include "sim/output/plate.hpp"
#include "sim/output/snapshots.hpp"
#include "sim/sph/solver.hpp"
#include "sim/tie/coupled.hpp"

namespace hvi::sim {

namespace {

// ---------------------------------------------------------------------------
// Symmetry: the modelled part keeps y >= impact.y (z >= impact.z).

struct Mapped {
  double y = 0.0, z = 0.0;
  bool flip_y = false, flip_z = false;
};

Mapped map_to_model(const Scene& s, double y, double z) {
  Mapped m{y, z, false, false};
  if (s.physics.symmetry_y && y < s.impact.y_m) {
    m.y = 2.0 * s.impact.y_m - y;
    m.flip_y = true;
  }
  if (s.physics.symmetry_z && z < s.impact.z_m) {
    m.z = 2.0 * s.impact.z_m - z;
    m.flip_z = true;
  }
  return m;
}

// Eq. 15 along the direction from the impact point to (y, z), th from z.
double along_path(double eyy, double ezz, double eyz, double dy, double dz) {
  const double r = std::hypot(dy, dz);
  if (r <= 0.0) return ezz;
  const double sn = dy / r, cs = dz / r;
  return ezz * cs * cs + eyy * sn * sn + 2.0 * eyz * sn * cs;
}

// ---------------------------------------------------------------------------
// What runs.

struct Model {
  const Scene& scene;
  std::unique_ptr<sph::Solver> sph;
  std::unique_ptr<fe::Solver> fe;
  std::unique_ptr<tie::Coupled> tie;  // both: declared last, destroyed first

  Model(const Scene& s, const SimulateOptions& o) : scene(s) {
    if (s.physics.near_field == NearField::sph) {
      sph::SolverOptions so;
      so.threads = o.threads;
      sph = std::make_unique<sph::Solver>(s, so);
    }
    if (s.physics.far_field == FarField::fe) {
      fe::Options fo;
      fo.threads = o.threads;
      // The tie: the SPH band within 2h of the region's edge lies inside FE elements.
      if (sph) fo.hole_inset_m = tie::hole_inset_m(s, *sph);
      fe = std::make_unique<fe::Solver>(s, fo);
    }
    if (sph && fe) tie = std::make_unique<tie::Coupled>(*sph, *fe);
  }

  double time() const { return sph ? sph->time() : fe->time(); }
  double stable_dt() const {
    if (tie) return tie->stable_dt();
    double dt = std::numeric_limits<double>::infinity();
    if (sph) dt = std::min(dt, sph->stable_dt());
    if (fe) dt = std::min(dt, fe->stable_dt());
    return dt;
  }
  // CPU seconds spent in each solver's (or the tie stepper's) advance.
  double sph_cpu_s = 0.0, fe_cpu_s = 0.0, coupled_cpu_s = 0.0;
  void advance(double dt) {
    if (tie) {
      CpuScope c(coupled_cpu_s);
      tie->advance(dt);
      return;
    }
    if (sph) {
      CpuScope c(sph_cpu_s);
      sph->advance(dt);
    }
    if (fe) {
      CpuScope c(fe_cpu_s);
      fe->advance(dt);
    }
  }
  std::vector<std::string> solvers() const {
    std::vector<std::string> v;
    if (sph) v.emplace_back("sph");
    if (fe) v.emplace_back("fe");
    if (tie) v.emplace_back("tie");
    return v;
  }
  std::size_t steps() const { return sph ? sph->steps() : fe->steps(); }
  double total_energy() const {
    if (tie) return tie->energy().total_j;
    double e = 0.0;
    if (sph) e += sph->energy().total_j();
    if (fe) {
      const auto en = fe->energy();
      e += en.total_j + en.dissipated_j - en.external_work_j;
    }
    return e;
  }
  double energy_scale() const {
    if (tie) return tie->energy().scale_j;
    double e = 0.0;
    if (sph) {
      const auto en = sph->energy();
      e += en.kinetic_j + en.internal_j;
    }
    if (fe) {
      const auto en = fe->energy();
      e += std::max(en.total_j, std::abs(en.external_work_j));
    }
    return e;
  }
};

// ---------------------------------------------------------------------------
// Gauges: each sample is one flat row of doubles.

constexpr std::size_t kProbeWidth = 11;  // p, rho, vx, vy, vz, s[6]
constexpr std::size_t kSensorWidth = 8;  // top: yy zz yz path, bottom: yy zz yz path

enum class Source { none, sph, fe };
const char* source_name(Source s) {
  switch (s) {
    case Source::sph:
      return "sph";
    case Source::fe:
      return "fe";
    case Source::none:
      break;
  }
  return "none";
}

struct ProbeSlot {
  ProbeSpec spec;
  Mapped at;
  Source source = Source::none;
  // FE: the elements it is read from (on a face, edge or node, the mean of
  // those meeting there: fe::ProbeHandle).
  fe::ProbeHandle fe_cells;
};

struct SensorSlot {
  SensorSpec spec;
  Mapped at;
  Source source = Source::none;
  // FE: the faces meeting at the gauge (on an element edge or node, the mean of
  // the elements there: fe::GaugeHandle).
  fe::GaugeHandle top, bottom;
};

bool inside_sph_region(const Scene& s, double y, double z, double margin) {
  const auto& r = s.resolution;
  return std::abs(y - s.impact.y_m) <= 0.5 * r.sph_region_y_m - margin &&
         std::abs(z - s.impact.z_m) <= 0.5 * r.sph_region_z_m - margin;
}

class Gauges {
 public:
  Gauges(const Scene& s, const Model& m) : scene_(s) {
    const double h = m.sph ? m.sph->smoothing_length() : 0.0;
    // Tied runs: the band within 2h of the SPH region's edge is driven by the
    // FE (its kinematics belong to the FE and its kernels are cut at the
    // edge), so gauges there are sampled from the FE, which holds the band.
    const double probe_margin = m.tie ? 2.0 * h : 0.0;
    const double sensor_margin = m.tie ? 2.0 * h : h;
    for (const auto& p : s.probes) {
      ProbeSlot slot{p, map_to_model(s, p.y_m, p.z_m), Source::none, {}};
      if (m.sph && inside_sph_region(s, slot.at.y, slot.at.z, probe_margin) &&
          m.sph->sample(p.x_m, slot.at.y, slot.at.z).valid) {
        slot.source = Source::sph;
      } else if (m.fe) {
        slot.fe_cells = m.fe->find_probe(p.x_m, slot.at.y, slot.at.z);
        if (slot.fe_cells.covered()) slot.source = Source::fe;
      }
      probes_.push_back(slot);
    }
    for (const auto& q : s.sensors) {
      SensorSlot slot{q, map_to_model(s, q.y_m, q.z_m), Source::none, {}, {}};
      if (m.sph && inside_sph_region(s, slot.at.y, slot.at.z, sensor_margin) &&
          m.sph->sample(top_x(m), slot.at.y, slot.at.z).valid &&
          m.sph->sample(bottom_x(m), slot.at.y, slot.at.z).valid) {
        slot.source = Source::sph;
      } else if (m.fe) {
        // fe::Solver reads a gauge on an element edge or node as the mean of the
        // elements meeting there. Off the FE grid or in its cut-out: not covered.
        auto top = m.fe->find_gauge(q.y_m, q.z_m, fe::Face::top);
        auto bottom = m.fe->find_gauge(q.y_m, q.z_m, fe::Face::bottom);
        if (top.covered() && bottom.covered()) {
          slot.top = std::move(top.handle);
          slot.bottom = std::move(bottom.handle);
          slot.source = Source::fe;
        }
      }
      sensors_.push_back(slot);
    }
  }

  std::size_t width() const {
    return probes_.size() * kProbeWidth + sensors_.size() * kSensorWidth;
  }
  const std::vector<ProbeSlot>& probes() const { return probes_; }
  const std::vector<SensorSlot>& sensors() const { return sensors_; }

  void sample(const Model& m, double* out) const {
    for (const auto& p : probes_) {
      switch (p.source) {
        case Source::sph:
          sample_sph_probe(*m.sph, p, out);
          break;
        case Source::fe:
          sample_fe_probe(*m.fe, p, out);
          break;
        case Source::none:
          std::fill(out, out + kProbeWidth, 0.0);
          break;
      }
      out += kProbeWidth;
    }
    for (const auto& q : sensors_) {
      std::array<double, 3> top{}, bottom{};
      if (q.source == Source::sph) {
        top = sph_strain(*m.sph, top_x(m), q);
        bottom = sph_strain(*m.sph, bottom_x(m), q);
      } else if (q.source == Source::fe) {
        const auto a = m.fe->strain(q.top), b = m.fe->strain(q.bottom);
        top = {a.eps_yy, a.eps_zz, a.eps_yz};
        bottom = {b.eps_yy, b.eps_zz, b.eps_yz};
      }
      const double dy = q.spec.y_m - scene_.impact.y_m, dz = q.spec.z_m - scene_.impact.z_m;
      for (const auto* f : {&top, &bottom}) {
        out[0] = (*f)[0];
        out[1] = (*f)[1];
        out[2] = (*f)[2];
        out[3] = along_path((*f)[0], (*f)[1], (*f)[2], dy, dz);
        out += 4;
      }
    }
  }

 private:
  static double top_x(const Model& m) { return m.sph->front_face_x() + 0.5 * m.sph->spacing(); }
  static double bottom_x(const Model& m) { return m.sph->back_face_x() - 0.5 * m.sph->spacing(); }

  // Strain tensor at the mirror image, mapped back to the gauge's side.
  static std::array<double, 3> sph_strain(const sph::Solver& sph, double x, const SensorSlot& q) {
    const auto s = sph.sample(x, q.at.y, q.at.z);
    if (!s.valid) return {0.0, 0.0, 0.0};
    const auto& g = s.displacement_gradient;  // du_a/dx_b at [3a + b]
    double eyz = 0.5 * (g[5] + g[7]);
    if (q.at.flip_y != q.at.flip_z) eyz = -eyz;
    return {g[4], g[8], eyz};
  }

  static void apply_mirror(const Mapped& at, double* out) {
    // out: p, rho, vx, vy, vz, sxx, syy, szz, sxy, sxz, syz
    if (at.flip_y) {
      out[3] = -out[3];
      out[8] = -out[8];
      out[10] = -out[10];
    }
    if (at.flip_z) {
      out[4] = -out[4];
      out[9] = -out[9];
      out[10] = -out[10];
    }
  }

  void sample_sph_probe(const sph::Solver& sph, const ProbeSlot& p, double* out) const {
    const auto s = sph.sample(p.spec.x_m, p.at.y, p.at.z);
    if (!s.valid) {
      // The material left the point (a hole, a spall gap): vacuum.
      std::fill(out, out + kProbeWidth, 0.0);
      return;
    }
    out[0] = s.p;
    out[1] = s.rho;
    out[2] = s.vx;
    out[3] = s.vy;
    out[4] = s.vz;
    for (int c = 0; c < 6; ++c) out[5 + c] = s.stress[c];
    apply_mirror(p.at, out);
  }

  void sample_fe_probe(const fe::Solver& fe, const ProbeSlot& p, double* out) const {
    const auto s = fe.probe(p.fe_cells);
    out[0] = s.p;
    out[1] = s.rho;
    for (int c = 0; c < 3; ++c) out[2 + c] = s.velocity[c];
    for (int c = 0; c < 6; ++c) out[5 + c] = s.stress[c];
    apply_mirror(p.at, out);
  }

  const Scene& scene_;
  std::vector<ProbeSlot> probes_;
  std::vector<SensorSlot> sensors_;
};

// ---------------------------------------------------------------------------

// Linear interpolation of rows a (time ta) and b (time tb) at t.
void lerp_row(const std::vector<double>& a, const std::vector<double>& b, double ta, double tb,
              double t, std::vector<double>& out) {
  const double w = tb > ta ? std::clamp((t - ta) / (tb - ta), 0.0, 1.0) : 1.0;
  out.resize(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = (1.0 - w) * a[i] + w * b[i];
}

void fill_histories(const Scene& scene, const Gauges& gauges, const std::vector<double>& rows,
                    std::size_t n, SimulationSummary& out) {
  const std::size_t w = gauges.width();
  std::size_t col = 0;
  const double rho0 = scene.target.material.density_kg_m3;
  for (const auto& p : gauges.probes()) {
    ProbeHistory h;
    h.id = p.spec.id;
    h.x_m = p.spec.x_m;
    h.y_m = p.spec.y_m;
    h.z_m = p.spec.z_m;
    h.source = source_name(p.source);
    GaugeSummary g;
    g.id = h.id;
    g.kind = "probe";
    g.x_m = h.x_m;
    g.y_m = h.y_m;
    g.z_m = h.z_m;
    g.covered = p.source != Source::none;
    g.source = h.source;
    if (g.covered) {
      for (std::size_t k = 0; k < n; ++k) {
        const double* r = &rows[k * w + col];
        h.pressure_pa.push_back(r[0]);
        h.density_kg_m3.push_back(r[1]);
        h.vx_m_s.push_back(r[2]);
        h.vy_m_s.push_back(r[3]);
        h.vz_m_s.push_back(r[4]);
        h.stress_pa.push_back({r[5], r[6], r[7], r[8], r[9], r[10]});
        g.peak_pressure_pa = std::max(g.peak_pressure_pa, r[0]);
        if (r[1] > 0.0) g.peak_compression = std::max(g.peak_compression, r[1] / rho0 - 1.0);
      }
      if (g.peak_pressure_pa > 0.0)
        for (std::size_t k = 0; k < n; ++k)
          if (h.pressure_pa[k] >= 0.5 * g.peak_pressure_pa) {
            // Interpolate the half-maximum crossing between samples.
            if (k > 0) {
              const double p0 = h.pressure_pa[k - 1], p1 = h.pressure_pa[k];
              const double f = (0.5 * g.peak_pressure_pa - p0) / (p1 - p0);
              g.arrival_s = out.time_s[k - 1] + f * (out.time_s[k] - out.time_s[k - 1]);
            } else {
              g.arrival_s = out.time_s[k];
            }
            break;
          }
    }
    out.probes.push_back(std::move(h));
    out.gauges.push_back(g);
    col += kProbeWidth;
  }
  for (const auto& q : gauges.sensors()) {
    SensorHistory h;
    h.id = q.spec.id;
    h.y_m = q.spec.y_m;
    h.z_m = q.spec.z_m;
    h.source = source_name(q.source);
    GaugeSummary g;
    g.id = h.id;
    g.kind = "sensor";
    g.y_m = h.y_m;
    g.z_m = h.z_m;
    g.x_m = -0.5 * scene.target.thickness_m;
    g.covered = q.source != Source::none;
    g.source = h.source;
    if (g.covered) {
      for (std::size_t k = 0; k < n; ++k) {
        const double* r = &rows[k * w + col];
        for (auto [face, off] : {std::pair{&h.top, 0}, std::pair{&h.bottom, 4}}) {
          face->eps_yy.push_back(r[off]);
          face->eps_zz.push_back(r[off + 1]);
          face->eps_yz.push_back(r[off + 2]);
          face->eps_path.push_back(r[off + 3]);
          g.peak_strain = std::max(g.peak_strain, std::abs(r[off + 3]));
        }
      }
      if (g.peak_strain > 0.0)
        for (std::size_t k = 0; k < n; ++k)
          if (std::max(std::abs(h.top.eps_path[k]), std::abs(h.bottom.eps_path[k])) >=
              0.1 * g.peak_strain) {
            g.arrival_s = out.time_s[k];
            break;
          }
      out.traces.traces.push_back({h.id + ".top", h.top.eps_path});
      out.traces.traces.push_back({h.id + ".bottom", h.bottom.eps_path});
    }
    out.sensors.push_back(std::move(h));
    out.gauges.push_back(g);
    col += kSensorWidth;
  }
}

// All files but summary.json (written last, with the timing of these).
void write_outputs(const Scene& scene, const SimulationSummary& s,
                   const std::filesystem::path& dir) {
  output::write_gauges_h5(dir / "gauges.h5", s, scene.time.gauge_rate_hz);
  std::vector<Sensor> covered;
  for (const auto& q : s.sensors)
    if (q.source != "none") covered.push_back({q.id, q.y_m, q.z_m});
  io::write_sensors(dir / "sensors.csv", covered);
  io::write_traces_csv(dir / "traces.csv", s.traces);
}

std::atomic<bool> g_interrupt{false};  // set by the signal handler only
std::atomic<int> g_signal{0};
std::atomic<int> g_guards{0};
void on_signal(int sig) {
  if (g_interrupt.load()) std::signal(sig, SIG_DFL);  // a second ^C kills
  g_signal.store(sig);
  g_interrupt.store(true);
}

}  // namespace

// ---------------------------------------------------------------------------

InterruptGuard::InterruptGuard() {
  if (g_guards.fetch_add(1) == 0) {
    g_interrupt.store(false);
    g_signal.store(0);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
  }
}
InterruptGuard::~InterruptGuard() {
  if (g_guards.fetch_sub(1) == 1) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  }
}
const std::atomic<bool>* InterruptGuard::flag() const {
  return &g_interrupt;
}
bool InterruptGuard::requested() const {
  return g_interrupt.load();
}
int InterruptGuard::exit_code() const {
  return g_interrupt.load() ? 128 + (g_signal.load() ? g_signal.load() : SIGINT) : 0;
}

nlohmann::json SimulationSummary::to_json() const {
  nlohmann::json j;
  j["scene"] = scene;
  j["scene_file"] = scene_file;
  j["overrides"] = overrides;
  if (!scene_as_run_json.empty())
    j["scene_as_run"] = nlohmann::json::parse(scene_as_run_json, nullptr, false);
  j["effects"] = effects;
  j["warnings"] = warnings;
  j["steps"] = steps;
  j["wall_s"] = wall_s;
  j["cpu_s"] = cpu_s;
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json();
  };
  auto& timing_j = j["timing_s"];
  timing_j["sph"] = opt(timing.sph);
  timing_j["fe"] = opt(timing.fe);
  timing_j["coupled"] = timing.coupled;
  timing_j["tie"] = timing.tie;
  timing_j["setup"] = timing.setup;
  timing_j["step_control"] = timing.step_control;
  timing_j["gauges"] = timing.gauges;
  timing_j["hole"] = timing.hole;
  timing_j["output"] = timing.output;
  timing_j["total"] = timing.total;
  j["solvers"] = solvers;
  j["sph_steps"] = sph_steps;
  j["fe_steps"] = fe_steps;
  j["end_time_s"] = end_time_s;
  if (first_contact_s) j["first_contact_s"] = *first_contact_s;
  j["energy_error"] = energy_error;
  j["particles"] = particles;
  j["elements"] = elements;
  j["particle_steps_per_s"] = particle_steps_per_s;
  j["element_steps_per_s"] = element_steps_per_s;
  j["interrupted"] = interrupted;
  if (!stop_reason.empty()) j["stop_reason"] = stop_reason;
  if (particles > 0) {
    j["perforated"] = perforated;
    j["hole_diameter_m"] = hole_diameter_m ? nlohmann::json(*hole_diameter_m) : nlohmann::json();
    if (maiden_hole_diameter_m) j["maiden_hole_diameter_m"] = *maiden_hole_diameter_m;
    j["failed_fraction"] = failed_fraction;
  }
  auto gs = nlohmann::json::array();
  for (const auto& g : gauges) {
    nlohmann::json o;
    o["id"] = g.id;
    o["kind"] = g.kind;
    o["x_m"] = g.x_m;
    o["y_m"] = g.y_m;
    o["z_m"] = g.z_m;
    o["covered"] = g.covered;
    o["source"] = g.source;
    o["peak_pressure_pa"] = g.peak_pressure_pa;
    o["peak_compression"] = g.peak_compression;
    o["arrival_s"] = g.arrival_s ? nlohmann::json(*g.arrival_s) : nlohmann::json();
    if (g.kind == "sensor") o["peak_strain"] = g.peak_strain;
    gs.push_back(o);
  }
  j["gauges"] = gs;
  return j;
}

SimulationSummary simulate(const Scene& scene, const SimulateOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_now();
  SimulationSummary out;
  auto& timing = out.timing;
  if (!options.out_dir.empty()) io::ensure_directory(options.out_dir);

  const double setup0 = cpu_now();
  Model model(scene, options);
  Gauges gauges(scene, model);
  timing.setup = cpu_now() - setup0;
  out.solvers = model.solvers();

  out.scene = scene.name;
  out.scene_file = scene.file.string();
  out.overrides = scene.overrides;
  out.scene_as_run_json = scene.as_run_json;
  out.effects = effects(scene);
  if (model.sph) out.particles = model.sph->size();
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
  const bool snapshotting = !options.out_dir.empty() && scene.time.snapshot_interval_s > 0.0;
  if (snapshotting) {
    CpuScope c(timing.output);
    if (model.sph) snapshots = std::make_unique<output::SnapshotSeries>(options.out_dir);
    if (model.fe) plate_snapshots = std::make_unique<output::PlateSeries>(options.out_dir);
  }
  double next_snapshot = 0.0;
  auto write_snapshots = [&](double time_s) {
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
  const double e0 = model.total_energy();
  const double e_scale0 = model.energy_scale();
  timing.step_control = cpu_now() - control0;
  double max_drift = 0.0;
  auto drift = [&] {
    CpuScope c(timing.step_control);
    const double scale = std::max(e_scale0, model.energy_scale());
    return scale > 0.0 ? std::abs(model.total_energy() - e0) / scale : 0.0;
  };

  Progress progress(scene.name.empty() ? "simulate" : "simulate " + scene.name, options.progress);
  double t = model.time();
  auto sample = [&](double* row_out) {
    CpuScope c(timing.gauges);
    gauges.sample(model, row_out);
  };
  sample(cur.data());
  double cur_t = t;
  // First sample at t = 0.
  while (taken < n_samples && static_cast<double>(taken) * gauge_dt <= t + 1e-15) {
    rows.insert(rows.end(), cur.begin(), cur.end());
    out.time_s.push_back(static_cast<double>(taken) * gauge_dt);
    ++taken;
  }
  if (snapshotting) write_snapshots(t);

  const auto loop0 = std::chrono::steady_clock::now();
  std::size_t steps = 0;
  std::optional<std::string> failure;
  while (t < end * (1.0 - 1e-12)) {
    if (options.stop && options.stop->load()) {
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
    if (snapshotting && t >= next_snapshot - 1e-15) write_snapshots(t);
    progress.update(t / end,
                    fmt::format("step {}  t {:.3g} us  dt {:.3g} ns", steps, t * 1e6, dt * 1e9));
  }
  progress.finish();
  const double loop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - loop0).count();

  out.steps = steps;
  out.end_time_s = t;
  out.energy_error = std::max(max_drift, drift());
  if (loop_s > 0.0) {
    out.particle_steps_per_s = static_cast<double>(out.particles * steps) / loop_s;
    out.element_steps_per_s = static_cast<double>(out.elements * steps) / loop_s;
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
  if (!options.out_dir.empty()) {
    // Everything but summary.json itself, which carries the figures.
    CpuScope c(timing.output);
    write_outputs(scene, out, options.out_dir);
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  timing.total = cpu_now() - cpu0;
  out.cpu_s = timing.total;
  if (!options.out_dir.empty()) io::write_json(options.out_dir / "summary.json", out.to_json());
  if (failure) throw NumericalError(*failure);
  return out;
}

}  // namespace hvi::sim
