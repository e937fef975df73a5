#include "sim/gauge_sampler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace hvi::sim {

namespace {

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

bool inside_sph_region(const Scene& s, double y, double z, double margin) {
  const auto& r = s.resolution;
  return std::abs(y - s.impact.y_m) <= 0.5 * r.sph_region_y_m - margin &&
         std::abs(z - s.impact.z_m) <= 0.5 * r.sph_region_z_m - margin;
}

double top_x(const RunModel& m) {
  return m.sph->front_face_x() + 0.5 * m.sph->spacing();
}
double bottom_x(const RunModel& m) {
  return m.sph->back_face_x() - 0.5 * m.sph->spacing();
}

// Strain tensor at the mirror image, mapped back to the gauge's side.
std::array<double, 3> sph_strain(const sph::PointSample& s, const SensorSlot& q) {
  if (!s.valid) return {0.0, 0.0, 0.0};
  const auto& g = s.displacement_gradient;  // du_a/dx_b at [3a + b]
  double eyz = 0.5 * (g[5] + g[7]);
  if (q.at.flip_y != q.at.flip_z) eyz = -eyz;
  return {g[4], g[8], eyz};
}

void apply_mirror(const Mapped& at, double* out) {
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

// The particle a material probe follows: the nearest to its point at t = 0,
// if one is within a spacing of it (else the probe is not in the particles).
std::optional<std::size_t> particle_at(const sph::Solver& sph, double x, double y, double z) {
  const auto& P = sph.particles();
  std::optional<std::size_t> best;
  double best_d2 = sph.spacing() * sph.spacing();
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double dx = P.x0[i] - x, dy = P.y0[i] - y, dz = P.z0[i] - z;
    const double d2 = dx * dx + dy * dy + dz * dz;
    if (d2 <= best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  return best;
}

void sample_sph_probe(const sph::PointSample& s, const ProbeSlot& p, double* out) {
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

}  // namespace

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

GaugeSampler::GaugeSampler(const Scene& s, RunModel& m) : scene_(s) {
  const double h = m.sph ? m.sph->smoothing_length() : 0.0;
  // Tied runs: the band within 2h of the SPH region's edge is driven by the
  // FE (its kinematics belong to the FE and its kernels are cut at the
  // edge), so gauges there are sampled from the FE, which holds the band.
  const double probe_margin = m.tie ? 2.0 * h : 0.0;
  const double sensor_margin = m.tie ? 2.0 * h : h;
  for (const auto& p : s.probes) {
    ProbeSlot slot{p, map_to_model(s, p.y_m, p.z_m), Source::none, {}, 0};
    if (p.follow == ProbeFrame::material) {
      // Only particles can be followed; the FE far field is not read.
      const auto i = m.sph ? particle_at(*m.sph, p.x_m, slot.at.y, slot.at.z) : std::nullopt;
      if (i && inside_sph_region(s, slot.at.y, slot.at.z, probe_margin)) {
        slot.particle = *i;
        slot.source = Source::sph;
      }
    } else if (m.sph && inside_sph_region(s, slot.at.y, slot.at.z, probe_margin) &&
               m.sph->sample(p.x_m, slot.at.y, slot.at.z).valid) {
      slot.source = Source::sph;
    } else if (m.fe) {
      slot.fe_cells = m.fe->find_probe(p.x_m, slot.at.y, slot.at.z);
      if (slot.fe_cells.covered()) {
        slot.source = Source::fe;
        m.fe->watch(slot.fe_cells);
      }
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
        m.fe->watch(slot.top);
        m.fe->watch(slot.bottom);
      }
    }
    sensors_.push_back(slot);
  }
  for (const auto& p : probes_) {
    if (p.source != Source::sph) continue;
    sph::SamplePoint q{p.spec.x_m, p.at.y, p.at.z, {}};
    if (p.spec.follow == ProbeFrame::material) q.follow = p.particle;
    sph_points_.push_back(q);
  }
  for (const auto& q : sensors_)
    if (q.source == Source::sph) {
      sph_points_.push_back({top_x(m), q.at.y, q.at.z, {}});
      sph_points_.push_back({bottom_x(m), q.at.y, q.at.z, {}});
    }
}

void GaugeSampler::sample(const RunModel& m, double* out) const {
  const std::vector<sph::PointSample> sph_samples =
      sph_points_.empty() ? std::vector<sph::PointSample>{} : m.sph->sample(sph_points_);
  std::size_t next = 0;
  for (const auto& p : probes_) {
    switch (p.source) {
      case Source::sph:
        sample_sph_probe(sph_samples[next++], p, out);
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
      top = sph_strain(sph_samples[next++], q);
      bottom = sph_strain(sph_samples[next++], q);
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

void GaugeSampler::sample_fe_probe(const fe::Solver& fe, const ProbeSlot& p, double* out) const {
  const auto s = fe.probe(p.fe_cells);
  out[0] = s.p;
  out[1] = s.rho;
  for (int c = 0; c < 3; ++c) out[2 + c] = s.velocity[c];
  for (int c = 0; c < 6; ++c) out[5 + c] = s.stress[c];
  apply_mirror(p.at, out);
}

void fill_histories(const Scene& scene, const GaugeSampler& gauges, const std::vector<double>& rows,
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

}  // namespace hvi::sim
