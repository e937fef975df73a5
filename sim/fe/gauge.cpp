// Surface gauges on the FE plate (see gauge.hpp for the contract).
#include "sim/fe/gauge.hpp"

#include <algorithm>
#include <cmath>

#include "sim/fe/grid_locate.hpp"

namespace hvi::sim::fe {

double along_path(const SurfaceStrain& s, double y, double z, double y_i, double z_i) {
  const double dy = y - y_i, dz = z - z_i, r = std::hypot(dy, dz);
  if (r == 0.0) return s.eps_zz;
  const double c = dz / r, sn = dy / r;
  return s.eps_zz * c * c + s.eps_yy * sn * sn + 2.0 * s.eps_yz * sn * c;
}

GaugeLookup find_gauge_faces(const Grid& g, const MirrorPlanes& mirrors, double y, double z,
                             Face face) {
  // The faces holding (y +- d, z +- d), d a millionth of an element, each once:
  // one inside an element, those meeting at an edge or node otherwise.
  const double d = 1e-6 * std::min(g.hy, g.hz);
  GaugeLookup out;
  GaugeHandle& h = out.handle;
  bool any_on_grid = false;  // a point on the plate's edge is on the plate (kOnGridTol)
  for (const double sy : {-d, d})
    for (const double sz : {-d, d}) {
      // (py, pz) the offset point, (gy, gz) the gauge, both in the modelled part.
      double py = y + sy, pz = z + sz, gy = y, gz = z;
      double sign = 1.0;
      if (mirrors.y && py < mirrors.y_m) {
        py = 2.0 * mirrors.y_m - py;
        gy = 2.0 * mirrors.y_m - gy;
        sign = -sign;
      }
      if (mirrors.z && pz < mirrors.z_m) {
        pz = 2.0 * mirrors.z_m - pz;
        gz = 2.0 * mirrors.z_m - gz;
        sign = -sign;
      }
      const auto cy = locate_on_axis(grid_coordinate(py, g.y0, g.hy), g.ny);
      const auto cz = locate_on_axis(grid_coordinate(pz, g.z0, g.hz), g.nz);
      if (!cy || !cz) continue;
      any_on_grid = true;
      const int j = cy->index, k = cz->index;
      if (g.has_hole() && g.in_hole(j, k)) continue;
      const int i = face == Face::top ? 0 : g.nx;
      GaugeCell c;
      c.nodes = {g.node(i, j, k), g.node(i, j, k + 1), g.node(i, j + 1, k),
                 g.node(i, j + 1, k + 1)};
      // The gauge's own local coordinates in that face (clamped to it).
      c.eta = local_coordinate(grid_coordinate(gy, g.y0, g.hy), j);
      c.zeta = local_coordinate(grid_coordinate(gz, g.z0, g.hz), k);
      c.sign_yz = sign;
      // A face and its mirror image count as two (their eps_yz cancel on the plane).
      const bool seen = std::any_of(h.cells.begin(), h.cells.end(), [&](const GaugeCell& e) {
        return e.nodes == c.nodes && e.sign_yz == c.sign_yz;
      });
      if (!seen) h.cells.push_back(c);
    }
  if (h.cells.empty()) {
    out.coverage = any_on_grid ? GaugeCoverage::in_cut_out : GaugeCoverage::off_plate;
    return out;
  }
  for (auto& c : h.cells) c.weight = 1.0 / static_cast<double>(h.cells.size());
  out.coverage = GaugeCoverage::covered;
  return out;
}

SurfaceStrain gauge_strain(const Grid& g, const double* uy, const double* uz,
                           const GaugeHandle& h) {
  const double dy = 1.0 / g.hy, dz = 1.0 / g.hz;
  SurfaceStrain out;
  for (const GaugeCell& c : h.cells) {
    const auto [n00, n01, n10, n11] = c.nodes;  // (j, k), (j, k+1), (j+1, k), (j+1, k+1)
    const double e = c.eta, z = c.zeta;
    const double eyy = ((1 - z) * (uy[n10] - uy[n00]) + z * (uy[n11] - uy[n01])) * dy;
    const double ezz = ((1 - e) * (uz[n01] - uz[n00]) + e * (uz[n11] - uz[n10])) * dz;
    const double duy_dz = ((1 - e) * (uy[n01] - uy[n00]) + e * (uy[n11] - uy[n10])) * dz;
    const double duz_dy = ((1 - z) * (uz[n10] - uz[n00]) + z * (uz[n11] - uz[n01])) * dy;
    out.eps_yy += c.weight * eyy;
    out.eps_zz += c.weight * ezz;
    out.eps_yz += c.weight * c.sign_yz * 0.5 * (duy_dz + duz_dy);
  }
  return out;
}

}  // namespace hvi::sim::fe
