// Building the FE far field from a scene: the named steps of fe::Solver's
// constructor (solver_impl.hpp), in the order it calls them.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "sim/fe/solver_impl.hpp"

namespace hvi::sim::fe {

void Solver::Impl::check_scene(const Scene& scene) {
  const auto& tg = scene.target;
  const Material& m = tg.material;
  if (scene.physics.far_field != FarField::fe)
    throw InputError("physics.far_field", "the FE solver needs far_field = \"fe\"");
  if (!(scene.resolution.fe_size_m > 0.0))
    throw InputError("resolution.fe_size_m", "expected an element size > 0 in m");
  if (!(tg.thickness_m > 0.0 && tg.size_y_m > 0.0 && tg.size_z_m > 0.0))
    throw InputError("target", "expected a plate with positive thickness and sizes");
  if (!(m.density_kg_m3 > 0.0 && m.shear_modulus_pa > 0.0 && m.bulk_sound_speed_m_s > 0.0))
    throw InputError("target.material", "the FE solver needs density, c0 and G0 > 0");
}

void Solver::Impl::set_material(const Scene& scene) {
  const Material& m = scene.target.material;
  rho = m.density_kg_m3;
  mu = m.shear_modulus_pa;
  lambda = m.bulk_modulus_pa() - 2.0 * mu / 3.0;
  cl = std::sqrt((lambda + 2.0 * mu) / rho);
  thickness = scene.target.thickness_m;
}

void Solver::Impl::build_grid(const Scene& scene) {
  const auto& tg = scene.target;
  const double h = scene.resolution.fe_size_m;
  int layers = scene.resolution.fe_layers;
  if (layers <= 0) layers = std::max(4, static_cast<int>(std::lround(tg.thickness_m / h)));
  g.nx = layers;
  g.hx = tg.thickness_m / layers;
  g.x0 = -0.5 * tg.thickness_m;
  mirrors.y = scene.physics.symmetry_y || opt.strip_y;
  sym_ymax = opt.strip_y;
  mirrors.z = scene.physics.symmetry_z;
  mirrors.y_m = scene.impact.y_m;
  mirrors.z_m = scene.impact.z_m;
  ylo = scene.physics.symmetry_y ? scene.impact.y_m : -0.5 * tg.size_y_m;
  yhi = 0.5 * tg.size_y_m;
  zlo = mirrors.z ? scene.impact.z_m : -0.5 * tg.size_z_m;
  zhi = 0.5 * tg.size_z_m;
  if (!(yhi > ylo) || !(zhi > zlo))
    throw InputError("impact", "the symmetry plane leaves no plate to model");
  g.ny = std::max(1, static_cast<int>(std::lround((yhi - ylo) / h)));
  g.nz = std::max(1, static_cast<int>(std::lround((zhi - zlo) / h)));
  g.hy = (yhi - ylo) / g.ny;
  g.hz = (zhi - zlo) / g.nz;
  g.y0 = ylo;
  g.z0 = zlo;
  if (scene.physics.symmetry_y) mirrors.y_m = ylo;
  if (mirrors.z) mirrors.z_m = zlo;
}

void Solver::Impl::cut_out_sph_region(const Scene& scene) {
  if (scene.physics.near_field == NearField::sph && opt.hole) {
    const double ry = scene.resolution.sph_region_y_m, rz = scene.resolution.sph_region_z_m;
    if (!(ry > 0.0 && rz > 0.0))
      throw InputError("resolution.sph_region_y_m",
                       "an SPH near field with an FE far field needs a finite SPH region");
    auto snap = [](double coord, double lo, double hh, int n) {
      return std::clamp(static_cast<int>(std::lround((coord - lo) / hh)), 0, n);
    };
    // The inset applies only where the SPH region ends inside the plate (a tied
    // edge): a region edge on or beyond the plate's edge or a symmetry plane is no
    // interface, and the hole stays open to it (no FE strip over untied SPH).
    const double in = std::max(0.0, opt.hole_inset_m);
    const double tol = 1e-9 * scene.resolution.fe_size_m;
    const double ya = scene.impact.y_m - 0.5 * ry, yb = scene.impact.y_m + 0.5 * ry;
    const double za = scene.impact.z_m - 0.5 * rz, zb = scene.impact.z_m + 0.5 * rz;
    // An edge given by the tie: the last element boundary before `at` (seen from outside the
    // region), so that no element reaches into the free particles, but not before `keep`,
    // which stays on the FE side.
    auto place = [&](const Options::HoleEdge& e, double lo, double hh, int n, bool low) {
      const double at = (e.at - lo) / hh, keep = (e.keep - lo) / hh;
      const int idx = low ? std::max(static_cast<int>(std::floor(at + 1e-9)),
                                     static_cast<int>(std::ceil(keep - 1e-9)))
                          : std::min(static_cast<int>(std::ceil(at - 1e-9)),
                                     static_cast<int>(std::floor(keep + 1e-9)));
      return std::clamp(idx, 0, n);
    };
    // Edge e: y low, y high, z low, z high. Untied (on the plate's edge or a symmetry
    // plane): open. Given by the tie: placed, and what it leaves uncovered between itself and
    // `at` (the driven rows' volume there) gives its mass to the edge's nodes (lump_masses).
    // Otherwise the inset rule.
    const double region[4] = {ya, yb, za, zb}, bound[4] = {ylo, yhi, zlo, zhi};
    int* index[4] = {&g.hole_j0, &g.hole_j1, &g.hole_k0, &g.hole_k1};
    for (int e = 0; e < 4; ++e) {
      const bool low = e % 2 == 0, along_y = e < 2;
      const double lo = along_y ? ylo : zlo, hh = along_y ? g.hy : g.hz;
      const int n = along_y ? g.ny : g.nz;
      const auto& edge = opt.hole_edges[static_cast<std::size_t>(e)];
      uncovered[e] = 0.0;
      if (low ? region[e] <= bound[e] + tol : region[e] >= bound[e] - tol) {
        *index[e] = low ? 0 : n;
      } else if (edge.set()) {
        *index[e] = place(edge, lo, hh, n, low);
        uncovered[e] = std::max(0.0, (low ? 1.0 : -1.0) * (edge.at - (lo + *index[e] * hh)));
      } else {
        *index[e] = snap(region[e] + (low ? in : -in), lo, hh, n);
      }
    }
    if (g.hole_j1 <= g.hole_j0) g.hole_j1 = std::min(g.ny, g.hole_j0 + 1);
    if (g.hole_k1 <= g.hole_k0) g.hole_k1 = std::min(g.nz, g.hole_k0 + 1);
    if (g.hole_j0 == 0 && g.hole_j1 == g.ny && g.hole_k0 == 0 && g.hole_k1 == g.nz)
      throw InputError("resolution.sph_region_y_m", "the SPH region covers the whole FE plate");
  }
  // The element kernel runs over unbroken stretches of a z line: the whole line,
  // or the parts either side of the hole.
  segments_plain = {{0, g.nz}};
  if (g.has_hole()) {
    if (g.hole_k0 > 0) segments_hole.push_back({0, g.hole_k0});
    if (g.hole_k1 < g.nz) segments_hole.push_back({g.hole_k1, g.nz});
  }
  const std::size_t hole_cols = g.has_hole() ? static_cast<std::size_t>(g.hole_j1 - g.hole_j0) *
                                                   static_cast<std::size_t>(g.hole_k1 - g.hole_k0)
                                             : 0;
  active_elements = static_cast<std::size_t>(g.nx) *
                    (static_cast<std::size_t>(g.ny) * static_cast<std::size_t>(g.nz) - hole_cols);
}

void Solver::Impl::build_element() {
  const auto k24 =
      element_stiffness(g.hx, g.hy, g.hz, lambda, mu, opt.integration, opt.hourglass_coefficient);
  blocks = detail::walsh_blocks(k24);
  const double corner = rho * g.hx * g.hy * g.hz / 8.0;
  const double w2 = detail::omega_max_squared(k24, corner);
  dt_stable = opt.safety * 2.0 / std::sqrt(w2);
  dt_eq14 = std::min({g.hx, g.hy, g.hz}) / cl;
}

void Solver::Impl::lump_masses() {
  const double corner = rho * g.hx * g.hy * g.hz / 8.0;
  n_nodes = g.node_count();
  for (int d = 0; d < 3; ++d) {
    u[d].assign(n_nodes, 0.0);
    v[d].assign(n_nodes, 0.0);
    a[d].assign(n_nodes, 0.0);
    im[d].assign(n_nodes, 0.0);
  }
  mass.assign(n_nodes, 0.0);
  for (int j = 0; j <= g.ny; ++j)
    for (int k = 0; k <= g.nz; ++k) {
      // The element columns around node column (j, k): a node on the cut-out's
      // boundary (some in it, some not) is a tie node.
      int in_hole = 0, active = 0;
      for (int dj = -1; dj <= 0; ++dj)
        for (int dk = -1; dk <= 0; ++dk) {
          const int jj = j + dj, kk = k + dk;
          if (jj < 0 || jj >= g.ny || kk < 0 || kk >= g.nz) continue;
          if (g.has_hole() && g.in_hole(jj, kk))
            ++in_hole;
          else
            ++active;
        }
      const bool is_tie = in_hole > 0 && active > 0;
      for (int i = 0; i <= g.nx; ++i) {
        const int layers_adj = (i > 0) + (i < g.nx);
        const double mn = corner * layers_adj * active;
        const std::size_t n = g.node(i, j, k);
        mass[n] = mn;
        if (mn > 0.0) {
          ++massive_nodes;
          for (int d = 0; d < 3; ++d) im[d][n] = 1.0 / mn;
          // A symmetry plane holds its normal displacement at zero (infinite mass).
          if ((mirrors.y && j == 0) || (sym_ymax && j == g.ny)) im[1][n] = 0.0;
          if (mirrors.z && k == 0) im[2][n] = 0.0;
        }
        if (is_tie) tie.push_back(n);
      }
    }
  // The band the cut-out's edges leave uncovered (cut_out_sph_region): rho times its depth
  // times each edge node's share of the edge face.
  if (g.has_hole()) {
    auto share = [](int n, int lo, int hi, double hh) {
      return (n == lo || n == hi) ? 0.5 * hh : hh;
    };
    for (int i = 0; i <= g.nx; ++i) {
      const double tx = share(i, 0, g.nx, g.hx);
      for (int e = 0; e < 4; ++e) {
        if (!(uncovered[e] > 0.0)) continue;
        if (e < 2) {
          const int j = e == 0 ? g.hole_j0 : g.hole_j1;
          for (int k = g.hole_k0; k <= g.hole_k1; ++k)
            add_mass(g.node(i, j, k),
                     rho * uncovered[e] * tx * share(k, g.hole_k0, g.hole_k1, g.hz));
        } else {
          const int k = e == 2 ? g.hole_k0 : g.hole_k1;
          for (int j = g.hole_j0; j <= g.hole_j1; ++j)
            add_mass(g.node(i, j, k),
                     rho * uncovered[e] * tx * share(j, g.hole_j0, g.hole_j1, g.hy));
        }
      }
    }
  }
  std::sort(tie.begin(), tie.end());
  coupling_slot.assign(n_nodes, -1);
}

void Solver::Impl::add_mass(std::size_t n, double m) {
  if (!(mass[n] > 0.0)) return;
  mass[n] += m;
  for (int d = 0; d < 3; ++d)
    if (im[d][n] > 0.0) im[d][n] = 1.0 / mass[n];
}

void Solver::Impl::build_absorbing_layer(const Scene& scene) {
  absorbing = scene.physics.absorbing_edges;
  if (!absorbing) return;
  const bool ylo_out = !mirrors.y, yhi_out = !sym_ymax, zlo_out = !mirrors.z;
  double extent = zhi - zlo;
  if (ylo_out || yhi_out) extent = std::min(extent, yhi - ylo);
  double w = opt.absorbing_width_m > 0.0 ? opt.absorbing_width_m : 0.2 * extent;
  w = std::max(w, 4.0 * std::max(g.hy, g.hz));
  const double cmax = 3.0 * opt.absorbing_strength * cl / w;
  damp.assign(n_nodes, 0.0);
  for (int j = 0; j <= g.ny; ++j)
    for (int k = 0; k <= g.nz; ++k) {
      const double y = g.y0 + j * g.hy, z = g.z0 + k * g.hz;
      double depth = zhi - z;
      if (zlo_out) depth = std::min(depth, z - zlo);
      if (ylo_out) depth = std::min(depth, y - ylo);
      if (yhi_out) depth = std::min(depth, yhi - y);
      if (depth >= w) continue;
      const double sv = (w - std::max(depth, 0.0)) / w;
      for (int i = 0; i <= g.nx; ++i) damp[g.node(i, j, k)] = cmax * sv * sv;
    }
}

void Solver::Impl::build_force_pulse(const Scene& scene) {
  if (!scene.force.enabled && !opt.force_history) return;
  pulse = true;
  history = opt.force_history ? opt.force_history : pulse_history(scene.force);
  pulse_nodes = pulse_weights(g, mirrors, scene.impact.y_m, scene.impact.z_m);
}

void Solver::Impl::choose_threads() {
  // Small grids run on one thread: a parallel region per step costs more than it
  // saves there (and far more on a loaded machine, where spinning threads wait).
  threads = opt.threads > 0 ? opt.threads : active_elements >= 50000 ? omp_get_max_threads() : 1;
  buffers.assign(static_cast<std::size_t>(threads),
                 std::vector<double>(24 * static_cast<std::size_t>(g.nz)));
}

void Solver::Impl::split_columns() {
  const int ranks = opt.comm.size();
  columns = {0, static_cast<std::size_t>(g.ny)};
  if (ranks == 1 || g.ny < 2 * ranks) return;
  // A column's cost is its elements: nx lines of the segments it has.
  auto elements_of = [&](const std::vector<std::pair<int, int>>& segs) {
    double n = 0.0;
    for (const auto& [kb, ke] : segs) n += ke - kb;
    return n * g.nx;
  };
  std::vector<double> weight(static_cast<std::size_t>(g.ny));
  for (int j = 0; j < g.ny; ++j) {
    const bool holed = g.has_hole() && j >= g.hole_j0 && j < g.hole_j1;
    weight[static_cast<std::size_t>(j)] = elements_of(holed ? segments_hole : segments_plain);
  }
  auto split = par::split_by_weight(weight, ranks);
  // Every rank needs two columns at least (one per colour keeps the boundary exchange simple).
  for (std::size_t r = 0; r + 1 < split.size(); ++r)
    if (split[r + 1] < split[r] + 2) return;
  columns = std::move(split);
}

}  // namespace hvi::sim::fe
