#include "sim/tie/coupled.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

#include <fmt/core.h>

#include "core/cpu_clock.hpp"
#include "core/error.hpp"
#include "sim/fe/grid_locate.hpp"

namespace hvi::sim::tie {

double hole_inset_m(const Scene& scene, const sph::Solver& sph) {
  return 2.0 * sph.smoothing_length() + 0.5 * scene.resolution.fe_size_m;
}

std::array<fe::Options::HoleEdge, 4> hole_edges(const Scene& scene, const sph::Solver& sph) {
  std::array<fe::Options::HoleEdge, 4> edges{};
  const auto& P = sph.particles();
  const auto driven = sph.driven_particles();
  if (driven.empty()) return edges;
  const double band = 2.0 * sph.smoothing_length() * (1.0 + 1e-9);
  const double ry = scene.resolution.sph_region_y_m, rz = scene.resolution.sph_region_z_m;
  // Per axis (y, z) and side (low, high): the region's edge, and the particles' coordinate.
  const double region[4] = {scene.impact.y_m - 0.5 * ry, scene.impact.y_m + 0.5 * ry,
                            scene.impact.z_m - 0.5 * rz, scene.impact.z_m + 0.5 * rz};
  for (int e = 0; e < 4; ++e) {
    const std::vector<double>& c = e < 2 ? P.y0 : P.z0;
    const bool low = (e % 2) == 0;
    const double sign = low ? 1.0 : -1.0;  // depth into the region = sign (c - edge)
    // The driven row deepest into the region from this edge, then the next row of the target.
    double keep = -1.0;
    for (const std::size_t i : driven) {
      const double d = sign * (c[i] - region[e]);
      if (d >= 0.0 && d < band) keep = std::max(keep, d);
    }
    if (keep < 0.0) continue;  // no driven particle along this edge: not tied
    double next = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.material[i] != 1) continue;
      const double d = sign * (c[i] - region[e]);
      if (d > keep * (1.0 + 1e-12) + 1e-15) next = std::min(next, d);
    }
    if (!std::isfinite(next)) continue;
    edges[static_cast<std::size_t>(e)].at = region[e] + sign * 0.5 * (keep + next);
    edges[static_cast<std::size_t>(e)].keep = region[e] + sign * keep;
  }
  return edges;
}

Coupled::Coupled(sph::Solver& sph, fe::Solver& fe, bool subcycling, double fe_step_fraction)
    : sph_(sph), fe_(fe) {
  const auto driven = sph_.driven_particles();
  const auto& P = sph_.particles();
  const auto& g = fe_.grid();
  is_driven_.assign(P.size(), 0);
  std::unordered_map<std::size_t, std::size_t> slot_of;
  bonds_.reserve(driven.size());
  for (const std::size_t i : driven) {
    is_driven_[i] = 1;
    Bond b;
    b.x0 = {P.x0[i], P.y0[i], P.z0[i]};
    const auto cell = fe::locate_in_grid(g, b.x0[0], b.x0[1], b.x0[2]);
    if (!cell)
      throw InputError("sim::tie",
                       fmt::format("driven SPH particle {} at ({:g}, {:g}, {:g}) m lies outside "
                                   "the FE grid",
                                   i, b.x0[0], b.x0[1], b.x0[2]));
    const int n[3] = {g.nx, g.ny, g.nz};
    int idx[3] = {cell->i, cell->j, cell->k};
    double loc[3] = {cell->xi, cell->eta, cell->zeta};
    // A particle on an element face next to the cut-out belongs to the FE side.
    for (int a = 1; a < 3 && g.has_hole() && g.in_hole(idx[1], idx[2]); ++a) {
      if (loc[a] < 1e-9 && idx[a] > 0) {
        --idx[a];
        loc[a] = 1.0;
        if (g.in_hole(idx[1], idx[2])) ++idx[a], loc[a] = 0.0;
      } else if (loc[a] > 1.0 - 1e-9 && idx[a] < n[a] - 1) {
        ++idx[a];
        loc[a] = 0.0;
        if (g.in_hole(idx[1], idx[2])) --idx[a], loc[a] = 1.0;
      }
    }
    if (g.has_hole() && g.in_hole(idx[1], idx[2]))
      throw InputError("sim::tie",
                       fmt::format("driven SPH particle {} at ({:g}, {:g}, {:g}) m lies in the FE "
                                   "cut-out: build the FE with hole_inset_m >= 2h",
                                   i, b.x0[0], b.x0[1], b.x0[2]));
    for (int a = 0; a < 2; ++a)
      for (int c = 0; c < 2; ++c)
        for (int d = 0; d < 2; ++d) {
          const int corner = 4 * a + 2 * c + d;
          const std::size_t node = g.node(idx[0] + a, idx[1] + c, idx[2] + d);
          auto [it, fresh] = slot_of.try_emplace(node, nodes_.size());
          if (fresh) nodes_.push_back(node);
          b.slot[static_cast<std::size_t>(corner)] = it->second;
          b.w[static_cast<std::size_t>(corner)] = (a ? loc[0] : 1.0 - loc[0]) *
                                                  (c ? loc[1] : 1.0 - loc[1]) *
                                                  (d ? loc[2] : 1.0 - loc[2]);
        }
    bonds_.push_back(b);
  }
  fe_.watch_nodes(nodes_);  // read on every rank at every step
  pos_.resize(3 * bonds_.size());
  vel_.resize(3 * bonds_.size());
  node_f_.resize(nodes_.size());
  subcycling_ = subcycling;
  fe_step_fraction_ = fe_step_fraction;
  owed_.assign(3 * bonds_.size(), 0.0);
}

double Coupled::stable_dt() const {
  return subcycling_ ? fe_step_fraction_ * fe_.stable_dt()
                     : std::min(sph_.stable_dt(), fe_.stable_dt());
}

double Coupled::time() const {
  return fe_.time();
}
std::size_t Coupled::steps() const {
  return steps_;
}
std::size_t Coupled::driven() const {
  return bonds_.size();
}
double Coupled::sph_cpu_s() const {
  return sph_cpu_s_;
}
double Coupled::fe_cpu_s() const {
  return fe_cpu_s_;
}
double Coupled::tie_cpu_s() const {
  return std::max(0.0, advance_cpu_s_ - sph_cpu_s_ - fe_cpu_s_);
}

void Coupled::advance(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw NumericalError(fmt::format("tie: step {} got dt = {:g} s", steps_ + 1, dt));
  CpuScope whole(advance_cpu_s_);
  if (subcycling_) return advance_subcycled(dt);
  // 1. SPH forces on the driven band -> nodal forces (partition of unity).
  set_coupling_forces(sph_.driven_forces(), 1.0);

  // 2. The FE step with these forces; the band's kinematics from it.
  fe_step_and_band(dt);
  // 3. SPH step; its drift carries the band to X + N u_{n+1}.
  {
    CpuScope c(sph_cpu_s_);
    sph_.advance(dt);
  }
  last_dt_ = dt;
  ++steps_;
}

// The FE step of dt with the coupling forces set, the FE's own quadrature of their work, and
// the driven band placed at X + N u_n moving with N v_{n+1/2}.
void Coupled::fe_step_and_band(double dt) {
  const std::size_t nb = bonds_.size();
  // Driven positions from u_n; node velocities before the step (for the work).
  std::vector<std::array<double, 3>> v_old(nodes_.size()), u_n(nodes_.size());
  for (std::size_t s = 0; s < nodes_.size(); ++s) {
    v_old[s] = fe_.velocity(nodes_[s]);
    u_n[s] = fe_.displacement(nodes_[s]);
  }
  const double h = 0.5 * (last_dt_ + dt);  // the FE's kick length at t_n
  {
    CpuScope c(fe_cpu_s_);
    fe_.advance(dt);
  }
  // The FE's own quadrature of this kick's work, split as the FE splits it: the half
  // with v_{n+1/2} belongs to [t_n, t_{n+1}] and is booked at the next step.
  double w = 0.0, ahead = 0.0;
  for (std::size_t s = 0; s < nodes_.size(); ++s) {
    const auto vn = fe_.velocity(nodes_[s]);
    for (std::size_t d = 0; d < 3; ++d) {
      w += node_f_[s][d] * 0.5 * v_old[s][d] * h;
      ahead += node_f_[s][d] * 0.5 * vn[d] * h;
    }
  }
  coupling_work_ += coupling_ahead_ + w;
  coupling_ahead_ = ahead;
  for (std::size_t k = 0; k < nb; ++k) {
    const Bond& b = bonds_[k];
    double x[3] = {b.x0[0], b.x0[1], b.x0[2]}, v[3] = {0.0, 0.0, 0.0};
    for (std::size_t a = 0; a < 8; ++a) {
      const std::size_t s = b.slot[a];
      const auto vn = fe_.velocity(nodes_[s]);
      for (std::size_t d = 0; d < 3; ++d) {
        x[d] += b.w[a] * u_n[s][d];
        v[d] += b.w[a] * vn[d];
      }
    }
    for (std::size_t d = 0; d < 3; ++d) {
      pos_[3 * k + d] = x[d];
      vel_[3 * k + d] = v[d];
    }
  }
  sph_.set_driven_state(pos_, vel_);
}

void Coupled::set_coupling_forces(const std::vector<double>& F, double scale) {
  std::fill(node_f_.begin(), node_f_.end(), std::array<double, 3>{});
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    const Bond& b = bonds_[k];
    for (std::size_t a = 0; a < 8; ++a) {
      auto& f = node_f_[b.slot[a]];
      for (std::size_t d = 0; d < 3; ++d) f[d] += b.w[a] * scale * F[3 * k + d];
    }
  }
  fe_.clear_coupling_forces();
  for (std::size_t s = 0; s < nodes_.size(); ++s) fe_.set_coupling_force(nodes_[s], node_f_[s]);
}

void Coupled::advance_subcycled(double dt) {
  // 1. This kick's impulse: what the band took and the FE has not yet had, plus the force now
  // over the first half of the coming step (the leapfrog kick is centred on t_n); what that
  // half actually brings is booked by the sub-steps below, so the next kick corrects it.
  const double h = 0.5 * (last_dt_ + dt);  // the FE's kick length at t_n
  std::vector<double> F = sph_.driven_forces();
  for (std::size_t i = 0; i < F.size(); ++i) owed_[i] += 0.5 * dt * F[i];
  set_coupling_forces(owed_, 1.0 / h);
  std::fill(owed_.begin(), owed_.end(), 0.0);
  for (std::size_t i = 0; i < F.size(); ++i) owed_[i] = -0.5 * dt * F[i];
  // 2. The FE step, its tie work, the band's kinematics for the SPH sub-steps.
  fe_step_and_band(dt);
  // 3. SPH sub-steps over dt, equal within each re-choice, each within the CFL step; every
  // half kick's impulse on the band is owed to the FE.
  double remaining = dt;
  while (remaining > 0.0) {
    const double n = std::ceil(remaining / sph_.stable_dt() - 1e-9);
    const double sub = n <= 1.0 ? remaining : remaining / n;
    // F holds the band's forces at the sub-step's start (the last evaluation's).
    for (std::size_t i = 0; i < F.size(); ++i) owed_[i] += 0.5 * sub * F[i];
    {
      CpuScope c(sph_cpu_s_);
      sph_.advance(sub);
    }
    F = sph_.driven_forces();
    for (std::size_t i = 0; i < F.size(); ++i) owed_[i] += 0.5 * sub * F[i];
    remaining = n <= 1.0 ? 0.0 : remaining - sub;
  }
  last_dt_ = dt;
  ++steps_;
}

std::array<double, 3> Coupled::momentum() const {
  std::array<double, 3> p{};
  const auto& P = sph_.particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (is_driven_[i]) continue;
    p[0] += P.mass[i] * P.vx[i];
    p[1] += P.mass[i] * P.vy[i];
    p[2] += P.mass[i] * P.vz[i];
  }
  fe_.synchronize();
  const std::size_t nn = fe_.grid().node_count();
  for (std::size_t n = 0; n < nn; ++n) {
    const double m = fe_.mass(n);
    if (m <= 0.0) continue;
    const auto v = fe_.velocity(n);
    for (std::size_t d = 0; d < 3; ++d) p[d] += m * v[d];
  }
  if (subcycling_) {
    for (std::size_t k = 0; k < bonds_.size(); ++k)
      for (std::size_t d = 0; d < 3; ++d) p[d] += owed_[3 * k + d];
  } else if (last_dt_ > 0.0) {
    const std::vector<double> F = sph_.driven_forces();
    for (std::size_t k = 0; k < bonds_.size(); ++k)
      for (std::size_t d = 0; d < 3; ++d) p[d] += 0.5 * last_dt_ * F[3 * k + d];
  }
  return p;
}

Energy Coupled::energy() const {
  Energy e;
  const auto sph = sph_.energy();  // a collective with distributed particles
  e.sph_internal_j = sph.internal_j;
  e.sph_kinetic_free_j = sph.kinetic_free_j;
  const auto fe = fe_.energy();
  e.fe_j = fe.total_j + fe.dissipated_j;
  e.coupling_work_j = coupling_work_;
  e.pulse_work_j = fe.external_work_j - e.coupling_work_j;
  e.sph_floor_j = sph.floor_j;
  e.total_j = e.sph_kinetic_free_j + e.sph_internal_j - e.sph_floor_j + e.fe_j - e.pulse_work_j;
  e.scale_j = e.sph_kinetic_free_j + std::abs(e.sph_internal_j) + e.fe_j;
  return e;
}

void Coupled::save_state(io::Archive& a) const {
  a.put("tie/coupling_work", coupling_work_);
  a.put("tie/coupling_ahead", coupling_ahead_);
  a.put("tie/last_dt", last_dt_);
  a.put("tie/steps", static_cast<double>(steps_));
  a.put("tie/owed", owed_);
}

void Coupled::load_state(const io::Archive& a) {
  coupling_work_ = a.scalar("tie/coupling_work");
  coupling_ahead_ = a.scalar("tie/coupling_ahead");
  last_dt_ = a.scalar("tie/last_dt");
  steps_ = a.count("tie/steps");
  owed_ = a.get("tie/owed", owed_.size());
}

}  // namespace hvi::sim::tie
