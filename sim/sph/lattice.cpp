// Initial SPH state of a scene on a cubic lattice (lattice.hpp).
#include "sim/sph/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/error.hpp"
#include "sim/scene_limits.hpp"

namespace hvi::sim::sph {

InitialState build_initial_state(const Scene& scene, double dx, double h, double gap_spacings) {
  InitialState state;
  Particles& P = state.particles;
  MirrorAxis& ay = state.mirrors.y;
  MirrorAxis& az = state.mirrors.z;
  double& front_x = state.front_x;
  double& back_x = state.back_x;
  auto add_particle = [&](double x, double y, double z, double vx, double vy, double vz, int mat) {
    const Material& m = mat == 0 ? scene.projectile.material : scene.target.material;
    P.x.push_back(x);
    P.y.push_back(y);
    P.z.push_back(z);
    P.vx.push_back(vx);
    P.vy.push_back(vy);
    P.vz.push_back(vz);
    P.rho.push_back(m.density_kg_m3);
    P.e.push_back(0.0);
    P.p.push_back(0.0);
    P.mass.push_back(m.density_kg_m3 * dx * dx * dx);
    P.h.push_back(h);
    for (auto& c : P.s) c.push_back(0.0);
    P.eps_p.push_back(0.0);
    P.damage.push_back(0.0);
    P.temperature.push_back(m.reference_temperature_k);
    P.viscosity_scale.push_back(1.0);
    P.material.push_back(static_cast<std::uint8_t>(mat));
    P.x0.push_back(x);
    P.y0.push_back(y);
    P.z0.push_back(z);
  };

  const auto& tg = scene.target;
  const auto& pr = scene.projectile;
  const double iy = scene.impact.y_m, iz = scene.impact.z_m;
  const auto& ph = scene.physics;

  // Lateral lattice: particle centres at o + (j + 1/2) dx.
  const double oy = ph.symmetry_y ? iy : ph.lateral_periodic ? -tg.size_y_m / 2 : iy - dx / 2;
  const double oz = ph.symmetry_z ? iz : ph.lateral_periodic ? -tg.size_z_m / 2 : iz - dx / 2;
  if (ph.symmetry_y) ay.lo_on = true, ay.lo = iy;
  if (ph.symmetry_z) az.lo_on = true, az.lo = iz;
  if (ph.lateral_periodic) {
    ay.hi_on = az.hi_on = true;
    ay.hi = tg.size_y_m / 2;
    az.hi = tg.size_z_m / 2;
    if (!ph.symmetry_y) ay.lo_on = true, ay.lo = -tg.size_y_m / 2;
    if (!ph.symmetry_z) az.lo_on = true, az.lo = -tg.size_z_m / 2;
  }
  const double tol = 1e-9 * dx;
  auto lattice = [&](double o, double lo, double hi, std::vector<double>& out) {
    out.clear();
    const auto j0 = static_cast<long>(std::ceil((lo - o) / dx - 0.5 - 1e-9));
    const auto j1 = static_cast<long>(std::floor((hi - o) / dx - 0.5 + 1e-9));
    for (long j = j0; j <= j1; ++j) {
      const double u = o + (static_cast<double>(j) + 0.5) * dx;
      if (u - dx / 2 >= lo - tol && u + dx / 2 <= hi + tol) out.push_back(u);
    }
  };

  // Target box.
  const int nx = std::max(1, static_cast<int>(std::lround(tg.thickness_m / dx)));
  front_x = -0.5 * nx * dx;
  back_x = 0.5 * nx * dx;
  const double ry =
      scene.resolution.sph_region_y_m > 0 ? scene.resolution.sph_region_y_m : tg.size_y_m;
  const double rz =
      scene.resolution.sph_region_z_m > 0 ? scene.resolution.sph_region_z_m : tg.size_z_m;
  double ylo = std::max(-tg.size_y_m / 2, iy - ry / 2),
         yhi = std::min(tg.size_y_m / 2, iy + ry / 2);
  double zlo = std::max(-tg.size_z_m / 2, iz - rz / 2),
         zhi = std::min(tg.size_z_m / 2, iz + rz / 2);
  const bool tie_ylo = ylo > -tg.size_y_m / 2 + tol, tie_yhi = yhi < tg.size_y_m / 2 - tol;
  const bool tie_zlo = zlo > -tg.size_z_m / 2 + tol, tie_zhi = zhi < tg.size_z_m / 2 - tol;
  if (ay.lo_on) ylo = std::max(ylo, ay.lo);
  if (az.lo_on) zlo = std::max(zlo, az.lo);
  if (ay.hi_on) yhi = std::min(yhi, ay.hi);
  if (az.hi_on) zhi = std::min(zhi, az.hi);

  // Projectile.
  const double a = pr.angle_deg * std::numbers::pi / 180.0;
  const double dir[3] = {std::cos(a), 0.0, std::sin(a)};
  if (!kAngleDeg.contains(pr.angle_deg))
    throw InputError("projectile.angle_deg",
                     "must be in " + kAngleDeg.str() + " degrees (grazing beyond)");
  const double V = pr.velocity_m_s;
  std::vector<double> px, py, pz;
  {
    const double R = pr.shape == Shape::sphere ? pr.diameter_m / 2 : pr.thickness_m / 2;
    const double c[3] = {front_x - (R + dx) * dir[0], iy, iz - (R + dx) * dir[2]};
    std::vector<double> ly, lz;
    if (pr.shape == Shape::sphere) {
      const double r = pr.diameter_m / 2;
      double l0 = c[1] - r, l1 = c[1] + r, m0 = c[2] - r, m1 = c[2] + r;
      if (ay.lo_on) l0 = std::max(l0, ay.lo);
      if (ay.hi_on) l1 = std::min(l1, ay.hi);
      if (az.lo_on) m0 = std::max(m0, az.lo);
      if (az.hi_on) m1 = std::min(m1, az.hi);
      // Centres within the sphere (not whole cells: a sphere of a few spacings
      // keeps its particles).
      auto centres = [&](double o, double lo, double hi, std::vector<double>& out) {
        out.clear();
        const auto j0 = static_cast<long>(std::ceil((lo - o) / dx - 0.5 - 1e-9));
        const auto j1 = static_cast<long>(std::floor((hi - o) / dx - 0.5 + 1e-9));
        for (long j = j0; j <= j1; ++j) out.push_back(o + (static_cast<double>(j) + 0.5) * dx);
      };
      centres(oy, l0 - dx / 2, l1 + dx / 2, ly);
      centres(oz, m0 - dx / 2, m1 + dx / 2, lz);
      if (ay.lo_on) std::erase_if(ly, [&](double u) { return u < ay.lo; });
      if (az.lo_on) std::erase_if(lz, [&](double u) { return u < az.lo; });
      if (ay.hi_on) std::erase_if(ly, [&](double u) { return u > ay.hi; });
      if (az.hi_on) std::erase_if(lz, [&](double u) { return u > az.hi; });
      const long kx = static_cast<long>(std::ceil(r / dx)) + 1;
      for (long k = -kx; k <= kx; ++k)
        for (double y : ly)
          for (double z : lz) {
            const double x = c[0] + static_cast<double>(k) * dx;
            const double d2 =
                (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]);
            if (d2 <= r * r * (1 + 1e-12)) {
              px.push_back(x);
              py.push_back(y);
              pz.push_back(z);
            }
          }
      // A sphere smaller than the lattice cell still gets its particle.
      if (px.empty() && r > 0) {
        px.push_back(c[0]);
        py.push_back(ly.empty() ? c[1] : ly.front());
        pz.push_back(lz.empty() ? c[2] : lz.front());
      }
    } else {
      const double d = pr.diameter_m > 0 ? pr.diameter_m : std::max(tg.size_y_m, tg.size_z_m);
      double l0 = iy - d / 2, l1 = iy + d / 2, m0 = iz - d / 2, m1 = iz + d / 2;
      if (ay.lo_on) l0 = std::max(l0, ay.lo);
      if (ay.hi_on) l1 = std::min(l1, ay.hi);
      if (az.lo_on) m0 = std::max(m0, az.lo);
      if (az.hi_on) m1 = std::min(m1, az.hi);
      lattice(oy, l0, l1, ly);
      lattice(oz, m0, m1, lz);
      const int nt = std::max(1, static_cast<int>(std::lround(pr.thickness_m / dx)));
      for (int k = 0; k < nt; ++k)
        for (double y : ly)
          for (double z : lz) {
            px.push_back(c[0] + (k - 0.5 * (nt - 1)) * dx);
            py.push_back(y);
            pz.push_back(z);
          }
    }
    if (px.empty()) throw InputError("projectile", "no SPH particle fits the projectile");
    // Slide along the path until the surface gap to the plate is gap_spacings.
    const double xmax = *std::max_element(px.begin(), px.end()) + dx / 2;
    const double shift = (front_x - gap_spacings * dx - xmax) / dir[0];
    for (std::size_t i = 0; i < px.size(); ++i)
      add_particle(px[i] + shift * dir[0], py[i], pz[i] + shift * dir[2], V * dir[0], 0.0,
                   V * dir[2], 0);
  }

  // Target.
  {
    std::vector<double> ly, lz;
    lattice(oy, ylo, yhi, ly);
    lattice(oz, zlo, zhi, lz);
    if (ly.empty() || lz.empty())
      throw InputError("resolution.sph_region_y_m", "the SPH region holds no particle");
    const bool tie = scene.physics.far_field == FarField::fe;
    for (int k = 0; k < nx; ++k)
      for (double y : ly)
        for (double z : lz) {
          const double x = (k - 0.5 * (nx - 1)) * dx;
          if (tie && ((tie_ylo && !ay.lo_on && y - ylo < 2 * h) || (tie_yhi && yhi - y < 2 * h) ||
                      (tie_zlo && !az.lo_on && z - zlo < 2 * h) || (tie_zhi && zhi - z < 2 * h)))
            state.driven.push_back(P.size());
          add_particle(x, y, z, 0.0, 0.0, 0.0, 1);
        }
  }
  return state;
}

}  // namespace hvi::sim::sph
