#include "sim/hole.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/sph/solver.hpp"

namespace hvi::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

HoleEstimate estimate_hole(const Scene& s, const sph::Solver& sph) {
  const auto& p = sph.particles();
  const double dx = sph.spacing(), c = 2.0 * dx;
  // Lips bent out of the plane still count as plate: half a thickness of slack.
  const double tol = std::max(dx, 0.5 * s.target.thickness_m);
  const double front = sph.front_face_x() - tol, back = sph.back_face_x() + tol;
  const auto& r = s.resolution;
  const double y_lo = s.physics.symmetry_y ? s.impact.y_m : s.impact.y_m - 0.5 * r.sph_region_y_m;
  const double z_lo = s.physics.symmetry_z ? s.impact.z_m : s.impact.z_m - 0.5 * r.sph_region_z_m;
  const double y_hi = s.impact.y_m + 0.5 * r.sph_region_y_m;
  const double z_hi = s.impact.z_m + 0.5 * r.sph_region_z_m;
  const int ny = std::max(1, static_cast<int>(std::floor((y_hi - y_lo) / c)));
  const int nz = std::max(1, static_cast<int>(std::floor((z_hi - z_lo) / c)));
  std::vector<double> initial(static_cast<std::size_t>(ny) * nz, 0.0), now(initial.size(), 0.0);
  auto cell = [&](double y, double z) -> long {
    const int j = static_cast<int>(std::floor((y - y_lo) / c));
    const int k = static_cast<int>(std::floor((z - z_lo) / c));
    if (j < 0 || j >= ny || k < 0 || k >= nz) return -1;
    return static_cast<long>(j) * nz + k;
  };
  // The plate as a whole moves (an SPH patch with free edges takes up the
  // impact's momentum): the band follows the median normal displacement of the
  // outer part of the patch, away from the hole.
  std::vector<double> outer_dx;
  const double ry = 0.5 * r.sph_region_y_m, rz = 0.5 * r.sph_region_z_m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.material[i] != 1) continue;
    const double fy = std::abs(p.y0[i] - s.impact.y_m) / ry,
                 fz = std::abs(p.z0[i] - s.impact.z_m) / rz;
    if (std::max(fy, fz) > 0.75) outer_dx.push_back(p.x[i] - p.x0[i]);
  }
  double shift = 0.0;
  if (!outer_dx.empty()) {
    std::nth_element(outer_dx.begin(), outer_dx.begin() + outer_dx.size() / 2, outer_dx.end());
    shift = outer_dx[outer_dx.size() / 2];
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.material[i] != 1) continue;
    if (auto k0 = cell(p.y0[i], p.z0[i]); k0 >= 0) initial[k0] += 1.0;
    if (p.x[i] - shift < front || p.x[i] - shift > back) continue;
    if (auto k1 = cell(p.y[i], p.z[i]); k1 >= 0) now[k1] += 1.0;
  }
  std::vector<double> missing(initial.size(), 0.0);
  for (std::size_t i = 0; i < initial.size(); ++i)
    missing[i] = initial[i] > 0 ? std::clamp(1.0 - now[i] / initial[i], 0.0, 1.0) : 0.0;
  // Seed: the cell at (just inside) the impact point.
  const double eps = 0.25 * c;
  const long seed = cell(s.physics.symmetry_y ? y_lo + eps : s.impact.y_m,
                         s.physics.symmetry_z ? z_lo + eps : s.impact.z_m);
  HoleEstimate h;
  if (seed < 0 || missing[seed] < 0.75) return h;
  std::vector<char> in(initial.size(), 0);
  std::vector<long> stack{seed};
  in[seed] = 1;
  while (!stack.empty()) {
    const long q = stack.back();
    stack.pop_back();
    const int j = static_cast<int>(q / nz), k = static_cast<int>(q % nz);
    const int nb[4][2] = {{j - 1, k}, {j + 1, k}, {j, k - 1}, {j, k + 1}};
    for (const auto& n : nb) {
      if (n[0] < 0 || n[0] >= ny || n[1] < 0 || n[1] >= nz) continue;
      const long w = static_cast<long>(n[0]) * nz + n[1];
      if (!in[w] && missing[w] >= 0.75) {
        in[w] = 1;
        stack.push_back(w);
      }
    }
  }
  // Area: the hole's cells plus the partly emptied ring around it.
  std::vector<char> counted(in);
  double area_cells = 0.0;
  for (long q = 0; q < static_cast<long>(in.size()); ++q) {
    if (!in[q]) continue;
    area_cells += missing[q];
    const int j = static_cast<int>(q / nz), k = static_cast<int>(q % nz);
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b) {
        const int jj = j + a, kk = k + b;
        if (jj < 0 || jj >= ny || kk < 0 || kk >= nz) continue;
        const long w = static_cast<long>(jj) * nz + kk;
        if (counted[w]) continue;
        counted[w] = 1;
        area_cells += missing[w];
      }
  }
  const double mult = (s.physics.symmetry_y ? 2.0 : 1.0) * (s.physics.symmetry_z ? 2.0 : 1.0);
  h.perforated = true;
  h.area_m2 = area_cells * c * c * mult;
  h.diameter_m = 2.0 * std::sqrt(h.area_m2 / kPi);
  return h;
}

}  // namespace hvi::sim
