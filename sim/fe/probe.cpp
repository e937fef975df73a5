// Reading the FE plate at a point (see probe.hpp for the contract).
#include "sim/fe/probe.hpp"

#include <algorithm>

namespace hvi::sim::fe {

ProbeHandle find_probe_cells(const Grid& g, double x, double y, double z) {
  ProbeHandle h;
  const double d = 1e-6 * std::min({g.hx, g.hy, g.hz});
  for (const double sx : {-d, d})
    for (const double sy : {-d, d})
      for (const double sz : {-d, d}) {
        auto c = locate_in_grid(g, x + sx, y + sy, z + sz);
        if (!c || g.in_hole(c->j, c->k)) continue;
        set_local_coordinates(g, x, y, z, *c);  // the point's own, in that cell
        const bool seen = std::any_of(h.cells.begin(), h.cells.end(), [&](const GridCell& e) {
          return e.i == c->i && e.j == c->j && e.k == c->k;
        });
        if (!seen) h.cells.push_back(*c);
      }
  return h;
}

PointSample probe_cells(const Grid& g, const ProbeMaterial& material, const double* const* u,
                        const double* const* v, const ProbeHandle& h) {
  PointSample out;
  if (!h.covered()) return out;
  out.valid = true;
  double grad[3][3] = {};
  const double hs[3] = {g.hx, g.hy, g.hz};
  const double wc = 1.0 / static_cast<double>(h.cells.size());
  for (const auto& c : h.cells) {
    const double loc[3] = {c.xi, c.eta, c.zeta};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int e = 0; e < 2; ++e) {
          const int off[3] = {a, b, e};
          double n[3], dn[3];
          for (int ax = 0; ax < 3; ++ax) {
            n[ax] = off[ax] ? loc[ax] : 1.0 - loc[ax];
            dn[ax] = (off[ax] ? 1.0 : -1.0) / hs[ax];
          }
          const std::size_t node = g.node(c.i + a, c.j + b, c.k + e);
          const double w = wc * n[0] * n[1] * n[2];
          const double dw[3] = {wc * dn[0] * n[1] * n[2], wc * n[0] * dn[1] * n[2],
                                wc * n[0] * n[1] * dn[2]};
          for (int r = 0; r < 3; ++r) {
            const double ur = u[r][node];
            out.displacement[static_cast<std::size_t>(r)] += w * ur;
            out.velocity[static_cast<std::size_t>(r)] += w * v[r][node];
            for (int q = 0; q < 3; ++q) grad[r][q] += ur * dw[q];
          }
        }
  }
  double eps[3][3];
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q) {
      eps[r][q] = 0.5 * (grad[r][q] + grad[q][r]);
      out.displacement_gradient[static_cast<std::size_t>(3 * r + q)] = grad[r][q];
    }
  const double tr = eps[0][0] + eps[1][1] + eps[2][2];
  auto sig = [&](int r, int q) {
    return 2.0 * material.mu * eps[r][q] + (r == q ? material.lambda * tr : 0.0);
  };
  constexpr int kRow[6] = {0, 1, 2, 0, 0, 1}, kCol[6] = {0, 1, 2, 1, 2, 2};
  for (std::size_t c = 0; c < 6; ++c) {
    out.strain[c] = eps[kRow[c]][kCol[c]];
    out.stress[c] = sig(kRow[c], kCol[c]);
  }
  out.p = -(out.stress[0] + out.stress[1] + out.stress[2]) / 3.0;
  out.rho = material.rho0 / (1.0 + tr);
  return out;
}

}  // namespace hvi::sim::fe
