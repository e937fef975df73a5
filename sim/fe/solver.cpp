// Explicit hex far field on a uniform grid (see solver.hpp for the contract).
#include "sim/fe/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"
#include "sim/fe/element.hpp"

namespace hvi::sim::fe {

using detail::axis_bit;

double along_path(const SurfaceStrain& s, double y, double z, double y_i, double z_i) {
  const double dy = y - y_i, dz = z - z_i, r = std::hypot(dy, dz);
  if (r == 0.0) return s.eps_zz;
  const double c = dz / r, sn = dy / r;
  return s.eps_zz * c * c + s.eps_yy * sn * sn + 2.0 * s.eps_yz * sn * c;
}

namespace {

struct SparseForce {
  std::size_t node;
  std::array<double, 3> f;
};

// Force of a whole line of elements (i, j, k in [kb, ke)) into buf[24][nk]
// (index (d * 8 + n) * nk + k - kb); the hot loop.
void line_forces(const detail::WalshBlocks& B, const double* const* u, const std::size_t* line,
                 std::size_t kb, std::size_t ke, double* __restrict buf) {
  const std::size_t nk = ke - kb;
  const double* __restrict ux = u[0];
  const double* __restrict uy = u[1];
  const double* __restrict uz = u[2];
  const double* __restrict pu[3] = {ux, uy, uz};
  double bb[8][3][3];
  for (int p = 0; p < 8; ++p)
    for (int d = 0; d < 3; ++d)
      for (int e = 0; e < 3; ++e)
        bb[p][d][e] = B.b[static_cast<std::size_t>(p)][static_cast<std::size_t>(d)]
                         [static_cast<std::size_t>(e)];
#pragma omp simd
  for (std::size_t q = 0; q < nk; ++q) {
    const std::size_t k = kb + q;
    double x[3][8];
    for (int d = 0; d < 3; ++d) {
      const double* __restrict ud = pu[d];
      for (int ab = 0; ab < 4; ++ab) {
        x[d][2 * ab] = ud[line[ab] + k];
        x[d][2 * ab + 1] = ud[line[ab] + k + 1];
      }
      // Forward butterflies along z, y, x: x[w] = sum_n W[n][w] u_n.
      for (int n = 0; n < 8; n += 2) {
        const double s = x[d][n] + x[d][n + 1], t = x[d][n + 1] - x[d][n];
        x[d][n] = s;
        x[d][n + 1] = t;
      }
      for (int n : {0, 1, 4, 5}) {
        const double s = x[d][n] + x[d][n + 2], t = x[d][n + 2] - x[d][n];
        x[d][n] = s;
        x[d][n + 2] = t;
      }
      for (int n = 0; n < 4; ++n) {
        const double s = x[d][n] + x[d][n + 4], t = x[d][n + 4] - x[d][n];
        x[d][n] = s;
        x[d][n + 4] = t;
      }
    }
    double g[3][8];
    for (int p = 0; p < 8; ++p) {
      const double x0 = x[0][p ^ 4], x1 = x[1][p ^ 2], x2 = x[2][p ^ 1];
      g[0][p ^ 4] = bb[p][0][0] * x0 + bb[p][0][1] * x1 + bb[p][0][2] * x2;
      g[1][p ^ 2] = bb[p][1][0] * x0 + bb[p][1][1] * x1 + bb[p][1][2] * x2;
      g[2][p ^ 1] = bb[p][2][0] * x0 + bb[p][2][1] * x1 + bb[p][2][2] * x2;
    }
    for (int d = 0; d < 3; ++d) {
      // Inverse: f_n = sum_w W[n][w] g_w.
      for (int n = 0; n < 4; ++n) {
        const double s = g[d][n] - g[d][n + 4], t = g[d][n] + g[d][n + 4];
        g[d][n] = s;
        g[d][n + 4] = t;
      }
      for (int n : {0, 1, 4, 5}) {
        const double s = g[d][n] - g[d][n + 2], t = g[d][n] + g[d][n + 2];
        g[d][n] = s;
        g[d][n + 2] = t;
      }
      for (int n = 0; n < 8; n += 2) {
        const double s = g[d][n] - g[d][n + 1], t = g[d][n] + g[d][n + 1];
        g[d][n] = s;
        g[d][n + 1] = t;
      }
      for (int n = 0; n < 8; ++n) buf[static_cast<std::size_t>(d * 8 + n) * nk + q] = g[d][n];
    }
  }
}

}  // namespace

struct Solver::Impl {
  Options opt;
  Grid g;
  double thickness = 0, rho = 0, lambda = 0, mu = 0, cl = 0;
  double dt_stable = 0, dt_eq14 = 0;
  detail::WalshBlocks blocks;
  std::size_t n_nodes = 0, active_elements = 0, massive_nodes = 0;
  std::vector<double> u[3], v[3], a[3], im[3];
  std::vector<double> mass;
  std::vector<double> damp;  // mass-proportional coefficient (1/s); empty when off
  std::vector<std::size_t> tie;
  // Element segments per (i, j) line: [kb, ke) pairs.
  std::vector<std::pair<int, int>> segments_plain, segments_hole;
  std::vector<std::vector<double>> buffers;  // per thread
  int threads = 1;
  // Loads.
  bool pulse = false;
  std::vector<SparseForce> pulse_nodes;  // unit-force weights (x component)
  std::function<double(double)> history;
  std::vector<SparseForce> coupling;
  std::vector<std::ptrdiff_t> coupling_slot;  // node -> index in coupling, or -1
  std::vector<SparseForce> ext_prev;          // external forces at the current time
  // State.
  double t = 0, dt_last = 0;
  std::size_t nsteps = 0;
  double work = 0, dissipated = 0, strain_energy = 0, initial_energy = 0;
  bool sym_y = false, sym_z = false, sym_ymax = false;
  double mirror_y = 0, mirror_z = 0;
  bool absorbing = false;

  void internal_forces();  // a[d] = K u (force, before conversion)
  std::vector<SparseForce> external_forces(double time) const;
  void finish_accelerations(const std::vector<SparseForce>& ext);
};

void Solver::Impl::internal_forces() {
  const std::size_t N = n_nodes;
  const int nx = g.nx, ny = g.ny;
#pragma omp parallel num_threads(threads)
  {
#pragma omp for schedule(static)
    for (std::size_t n = 0; n < N; ++n) a[0][n] = a[1][n] = a[2][n] = 0.0;
    std::vector<double>& buf = buffers[static_cast<std::size_t>(omp_get_thread_num())];
    const double* uu[3] = {u[0].data(), u[1].data(), u[2].data()};
    for (int colour = 0; colour < 2; ++colour) {
#pragma omp for schedule(static)
      for (int j = colour; j < ny; j += 2) {
        const bool holed = g.has_hole() && j >= g.hole_j0 && j < g.hole_j1;
        const auto& segs = holed ? segments_hole : segments_plain;
        for (int i = 0; i < nx; ++i) {
          const std::size_t line[4] = {g.node(i, j, 0), g.node(i, j + 1, 0), g.node(i + 1, j, 0),
                                       g.node(i + 1, j + 1, 0)};
          for (const auto& [kb0, ke0] : segs) {
            const auto kb = static_cast<std::size_t>(kb0), ke = static_cast<std::size_t>(ke0);
            const std::size_t nk = ke - kb;
            line_forces(blocks, uu, line, kb, ke, buf.data());
            for (int d = 0; d < 3; ++d) {
              double* __restrict f = a[d].data();
              for (int ab = 0; ab < 4; ++ab) {
                // Corner n = 4a + 2b + c with (a, b) = (ab >> 1, ab & 1).
                const int n0 = 4 * (ab >> 1) + 2 * (ab & 1);
                const double* __restrict b0 =
                    buf.data() + static_cast<std::size_t>(d * 8 + n0) * nk;
                const double* __restrict b1 = b0 + nk;
                double* __restrict fl = f + line[ab] + kb;
                for (std::size_t q = 0; q < nk; ++q) fl[q] += b0[q];
                for (std::size_t q = 0; q < nk; ++q) fl[q + 1] += b1[q];
              }
            }
          }
        }
      }
    }
  }
}

std::vector<SparseForce> Solver::Impl::external_forces(double time) const {
  std::vector<SparseForce> out;
  if (pulse) {
    const double F = history(time);
    if (F != 0.0)
      for (const auto& p : pulse_nodes)
        out.push_back({p.node, {F * p.f[0], F * p.f[1], F * p.f[2]}});
  }
  for (const auto& c : coupling) out.push_back(c);
  return out;
}

// a holds K u; turn it into accelerations (F_ext - K u) / m and record the strain energy.
void Solver::Impl::finish_accelerations(const std::vector<SparseForce>& ext) {
  double se = 0.0;
  const std::size_t N = n_nodes;
#pragma omp parallel for reduction(+ : se) schedule(static) num_threads(threads)
  for (std::size_t n = 0; n < N; ++n) {
    se += u[0][n] * a[0][n] + u[1][n] * a[1][n] + u[2][n] * a[2][n];
    a[0][n] *= -im[0][n];
    a[1][n] *= -im[1][n];
    a[2][n] *= -im[2][n];
  }
  strain_energy = 0.5 * se;
  for (const auto& e : ext)
    for (int d = 0; d < 3; ++d) a[d][e.node] += e.f[static_cast<std::size_t>(d)] * im[d][e.node];
}

Solver::Solver(const Scene& scene, Options options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.opt = std::move(options);
  const auto& tg = scene.target;
  const Material& m = tg.material;
  if (scene.physics.far_field != FarField::fe)
    throw InputError("physics.far_field", "the FE solver needs far_field = \"fe\"");
  const double h = scene.resolution.fe_size_m;
  if (!(h > 0.0)) throw InputError("resolution.fe_size_m", "expected an element size > 0 in m");
  if (!(tg.thickness_m > 0.0 && tg.size_y_m > 0.0 && tg.size_z_m > 0.0))
    throw InputError("target", "expected a plate with positive thickness and sizes");
  if (!(m.density_kg_m3 > 0.0 && m.shear_modulus_pa > 0.0 && m.bulk_sound_speed_m_s > 0.0))
    throw InputError("target.material", "the FE solver needs density, c0 and G0 > 0");
  s.rho = m.density_kg_m3;
  s.mu = m.shear_modulus_pa;
  s.lambda = m.bulk_modulus_pa() - 2.0 * s.mu / 3.0;
  s.cl = std::sqrt((s.lambda + 2.0 * s.mu) / s.rho);
  s.thickness = tg.thickness_m;

  // Grid.
  Grid& g = s.g;
  int layers = scene.resolution.fe_layers;
  if (layers <= 0) layers = std::max(4, static_cast<int>(std::lround(tg.thickness_m / h)));
  g.nx = layers;
  g.hx = tg.thickness_m / layers;
  g.x0 = -0.5 * tg.thickness_m;
  s.sym_y = scene.physics.symmetry_y || s.opt.strip_y;
  s.sym_ymax = s.opt.strip_y;
  s.sym_z = scene.physics.symmetry_z;
  s.mirror_y = scene.impact.y_m;
  s.mirror_z = scene.impact.z_m;
  const double ylo = scene.physics.symmetry_y ? scene.impact.y_m : -0.5 * tg.size_y_m;
  const double yhi = 0.5 * tg.size_y_m;
  const double zlo = s.sym_z ? scene.impact.z_m : -0.5 * tg.size_z_m;
  const double zhi = 0.5 * tg.size_z_m;
  if (!(yhi > ylo) || !(zhi > zlo))
    throw InputError("impact", "the symmetry plane leaves no plate to model");
  g.ny = std::max(1, static_cast<int>(std::lround((yhi - ylo) / h)));
  g.nz = std::max(1, static_cast<int>(std::lround((zhi - zlo) / h)));
  g.hy = (yhi - ylo) / g.ny;
  g.hz = (zhi - zlo) / g.nz;
  g.y0 = ylo;
  g.z0 = zlo;
  if (scene.physics.symmetry_y) s.mirror_y = ylo;
  if (s.sym_z) s.mirror_z = zlo;
  if (scene.physics.near_field == NearField::sph && s.opt.hole) {
    const double ry = scene.resolution.sph_region_y_m, rz = scene.resolution.sph_region_z_m;
    if (!(ry > 0.0 && rz > 0.0))
      throw InputError("resolution.sph_region_y_m",
                       "an SPH near field with an FE far field needs a finite SPH region");
    auto snap = [](double v, double lo, double hh, int n) {
      return std::clamp(static_cast<int>(std::lround((v - lo) / hh)), 0, n);
    };
    g.hole_j0 = snap(scene.impact.y_m - 0.5 * ry, ylo, g.hy, g.ny);
    g.hole_j1 = snap(scene.impact.y_m + 0.5 * ry, ylo, g.hy, g.ny);
    g.hole_k0 = snap(scene.impact.z_m - 0.5 * rz, zlo, g.hz, g.nz);
    g.hole_k1 = snap(scene.impact.z_m + 0.5 * rz, zlo, g.hz, g.nz);
    if (g.hole_j1 <= g.hole_j0) g.hole_j1 = std::min(g.ny, g.hole_j0 + 1);
    if (g.hole_k1 <= g.hole_k0) g.hole_k1 = std::min(g.nz, g.hole_k0 + 1);
    if (g.hole_j0 == 0 && g.hole_j1 == g.ny && g.hole_k0 == 0 && g.hole_k1 == g.nz)
      throw InputError("resolution.sph_region_y_m", "the SPH region covers the whole FE plate");
  }
  s.segments_plain = {{0, g.nz}};
  if (g.has_hole()) {
    if (g.hole_k0 > 0) s.segments_hole.push_back({0, g.hole_k0});
    if (g.hole_k1 < g.nz) s.segments_hole.push_back({g.hole_k1, g.nz});
  }
  const std::size_t hole_cols = g.has_hole() ? static_cast<std::size_t>(g.hole_j1 - g.hole_j0) *
                                                   static_cast<std::size_t>(g.hole_k1 - g.hole_k0)
                                             : 0;
  s.active_elements = static_cast<std::size_t>(g.nx) *
                      (static_cast<std::size_t>(g.ny) * static_cast<std::size_t>(g.nz) - hole_cols);

  // Element.
  const auto k24 = element_stiffness(g.hx, g.hy, g.hz, s.lambda, s.mu, s.opt.integration,
                                     s.opt.hourglass_coefficient);
  s.blocks = detail::walsh_blocks(k24);
  const double corner = s.rho * g.hx * g.hy * g.hz / 8.0;
  const double w2 = detail::omega_max_squared(k24, corner);
  s.dt_stable = s.opt.safety * 2.0 / std::sqrt(w2);
  s.dt_eq14 = std::min({g.hx, g.hy, g.hz}) / s.cl;

  // Masses, constraints, tie nodes.
  s.n_nodes = g.node_count();
  for (int d = 0; d < 3; ++d) {
    s.u[d].assign(s.n_nodes, 0.0);
    s.v[d].assign(s.n_nodes, 0.0);
    s.a[d].assign(s.n_nodes, 0.0);
    s.im[d].assign(s.n_nodes, 0.0);
  }
  s.mass.assign(s.n_nodes, 0.0);
  for (int j = 0; j <= g.ny; ++j)
    for (int k = 0; k <= g.nz; ++k) {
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
      const bool tie = in_hole > 0 && active > 0;
      for (int i = 0; i <= g.nx; ++i) {
        const int layers_adj = (i > 0) + (i < g.nx);
        const double mn = corner * layers_adj * active;
        const std::size_t n = g.node(i, j, k);
        s.mass[n] = mn;
        if (mn > 0.0) {
          ++s.massive_nodes;
          for (int d = 0; d < 3; ++d) s.im[d][n] = 1.0 / mn;
          if ((s.sym_y && j == 0) || (s.sym_ymax && j == g.ny)) s.im[1][n] = 0.0;
          if (s.sym_z && k == 0) s.im[2][n] = 0.0;
        }
        if (tie) s.tie.push_back(n);
      }
    }
  std::sort(s.tie.begin(), s.tie.end());
  s.coupling_slot.assign(s.n_nodes, -1);

  // Absorbing layer at the outer in-plane edges.
  s.absorbing = scene.physics.absorbing_edges;
  if (s.absorbing) {
    const bool ylo_out = !s.sym_y, yhi_out = !s.sym_ymax, zlo_out = !s.sym_z;
    double extent = zhi - zlo;
    if (ylo_out || yhi_out) extent = std::min(extent, yhi - ylo);
    double w = s.opt.absorbing_width_m > 0.0 ? s.opt.absorbing_width_m : 0.2 * extent;
    w = std::max(w, 4.0 * std::max(g.hy, g.hz));
    const double cmax = 3.0 * s.opt.absorbing_strength * s.cl / w;
    s.damp.assign(s.n_nodes, 0.0);
    for (int j = 0; j <= g.ny; ++j)
      for (int k = 0; k <= g.nz; ++k) {
        const double y = g.y0 + j * g.hy, z = g.z0 + k * g.hz;
        double depth = zhi - z;
        if (zlo_out) depth = std::min(depth, z - zlo);
        if (ylo_out) depth = std::min(depth, y - ylo);
        if (yhi_out) depth = std::min(depth, yhi - y);
        if (depth >= w) continue;
        const double sv = (w - std::max(depth, 0.0)) / w;
        for (int i = 0; i <= g.nx; ++i) s.damp[g.node(i, j, k)] = cmax * sv * sv;
      }
  }

  // Force pulse: bilinear weights on the front-face element containing the point.
  const auto& fp = scene.force;
  if (fp.enabled || s.opt.force_history) {
    s.pulse = true;
    if (s.opt.force_history) {
      s.history = s.opt.force_history;
    } else {
      const double A = fp.amplitude_n, T = fp.duration_s, rise = fp.rise_s;
      if (!(A > 0.0)) throw InputError("force.amplitude_n", "expected a peak force > 0 N");
      if (!(T > 0.0)) throw InputError("force.duration_s", "expected a duration > 0 s");
      if (fp.shape == "hann") {
        s.history = [A, T](double tt) {
          if (tt <= 0.0 || tt >= T) return 0.0;
          const double sv = std::sin(std::numbers::pi * tt / T);
          return A * sv * sv;
        };
      } else if (fp.shape == "step-release") {
        s.history = [A, T, rise](double tt) {
          if (tt < 0.0 || tt >= T) return 0.0;
          return rise > 0.0 ? A * std::min(tt / rise, 1.0) : A;
        };
      } else {
        throw InputError("force.shape", "expected hann or step-release, got '" + fp.shape + "'");
      }
    }
    const double yi = scene.impact.y_m, zi = scene.impact.z_m;
    const double ey = (yi - g.y0) / g.hy, ez = (zi - g.z0) / g.hz;
    if (ey < -1e-9 || ey > g.ny + 1e-9 || ez < -1e-9 || ez > g.nz + 1e-9)
      throw InputError("impact", "the force point lies outside the FE plate");
    const int j = std::clamp(static_cast<int>(std::floor(ey)), 0, g.ny - 1);
    const int k = std::clamp(static_cast<int>(std::floor(ez)), 0, g.nz - 1);
    if (g.has_hole() && g.in_hole(j, k))
      throw InputError("force", "the force point lies inside the SPH region");
    const double eta = std::clamp(ey - j, 0.0, 1.0), zeta = std::clamp(ez - k, 0.0, 1.0);
    double share = 1.0;
    const double tol = 1e-9;
    if (s.sym_y && std::abs(yi - g.y0) <= tol * g.hy) share *= 0.5;
    if (s.sym_z && std::abs(zi - g.z0) <= tol * g.hz) share *= 0.5;
    const double wts[4] = {(1 - eta) * (1 - zeta), (1 - eta) * zeta, eta * (1 - zeta), eta * zeta};
    const std::size_t nn[4] = {g.node(0, j, k), g.node(0, j, k + 1), g.node(0, j + 1, k),
                               g.node(0, j + 1, k + 1)};
    for (int q = 0; q < 4; ++q)
      if (wts[q] > 0.0) s.pulse_nodes.push_back({nn[q], {share * wts[q], 0.0, 0.0}});
  }

  // Small grids run on one thread: a parallel region per step costs more than it
  // saves there (and far more on a loaded machine, where spinning threads wait).
  s.threads = s.opt.threads > 0            ? s.opt.threads
              : s.active_elements >= 50000 ? omp_get_max_threads()
                                           : 1;
  s.buffers.assign(static_cast<std::size_t>(s.threads),
                   std::vector<double>(24 * static_cast<std::size_t>(g.nz)));
  s.ext_prev = s.external_forces(0.0);
  s.internal_forces();
  s.finish_accelerations(s.ext_prev);
}

Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

double Solver::stable_dt() const {
  return impl_->dt_stable;
}
double Solver::eq14_dt() const {
  return impl_->dt_eq14;
}

void Solver::advance(double dt) {
  begin_step(dt);
  end_step();
}

void Solver::begin_step(double dt) {
  Impl& s = *impl_;
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw NumericalError(fmt::format("fe: step {} got dt = {:g} s", s.nsteps, dt));
  const double hdt = 0.5 * dt;
  const std::size_t N = s.n_nodes;
  double diss = 0.0;
  if (s.absorbing) {
#pragma omp parallel for reduction(+ : diss) schedule(static) num_threads(s.threads)
    for (std::size_t n = 0; n < N; ++n) {
      const double c = s.damp[n];
      double v2 = 0.0;
      for (int d = 0; d < 3; ++d) {
        const double vd = s.v[d][n];
        v2 += vd * vd;
        const double vh = vd + hdt * (s.a[d][n] - c * vd);
        s.v[d][n] = vh;
        s.u[d][n] += dt * vh;
      }
      diss += hdt * c * s.mass[n] * v2;
    }
  } else {
#pragma omp parallel for schedule(static) num_threads(s.threads)
    for (std::size_t n = 0; n < N; ++n)
      for (int d = 0; d < 3; ++d) {
        const double vh = s.v[d][n] + hdt * s.a[d][n];
        s.v[d][n] = vh;
        s.u[d][n] += dt * vh;
      }
  }
  s.dissipated += diss;
  // Work of the forces at the old time over the drift (trapezoid, first half).
  for (const auto& e : s.ext_prev)
    for (int d = 0; d < 3; ++d) s.work += hdt * s.v[d][e.node] * e.f[static_cast<std::size_t>(d)];
  s.dt_last = dt;
  s.t += dt;
}

void Solver::end_step() {
  Impl& s = *impl_;
  const double dt = s.dt_last, hdt = 0.5 * dt;
  auto ext = s.external_forces(s.t);
  for (const auto& e : ext)
    for (int d = 0; d < 3; ++d) s.work += hdt * s.v[d][e.node] * e.f[static_cast<std::size_t>(d)];
  s.internal_forces();
  s.finish_accelerations(ext);
  const std::size_t N = s.n_nodes;
  double diss = 0.0;
  bool bad = false;
  if (s.absorbing) {
#pragma omp parallel for reduction(+ : diss) reduction(|| : bad) schedule(static) num_threads(s.threads)
    for (std::size_t n = 0; n < N; ++n) {
      const double c = s.damp[n], den = 1.0 / (1.0 + hdt * c);
      double v2 = 0.0;
      for (int d = 0; d < 3; ++d) {
        const double vn = (s.v[d][n] + hdt * s.a[d][n]) * den;
        s.v[d][n] = vn;
        v2 += vn * vn;
      }
      diss += hdt * c * s.mass[n] * v2;
      bad = bad || !std::isfinite(v2);
    }
  } else {
#pragma omp parallel for reduction(|| : bad) schedule(static) num_threads(s.threads)
    for (std::size_t n = 0; n < N; ++n) {
      double v2 = 0.0;
      for (int d = 0; d < 3; ++d) {
        const double vn = s.v[d][n] + hdt * s.a[d][n];
        s.v[d][n] = vn;
        v2 += vn * vn;
      }
      bad = bad || !std::isfinite(v2);
    }
  }
  s.dissipated += diss;
  s.ext_prev = std::move(ext);
  ++s.nsteps;
  if (bad || !std::isfinite(s.strain_energy))
    throw NumericalError(
        fmt::format("fe: non-finite nodal velocity at step {} (t = {:g} s, dt = {:g} s, "
                    "stable dt = {:g} s)",
                    s.nsteps, s.t, dt, s.dt_stable));
}

double Solver::time() const {
  return impl_->t;
}
std::size_t Solver::steps() const {
  return impl_->nsteps;
}
std::size_t Solver::elements() const {
  return impl_->active_elements;
}
std::size_t Solver::nodes() const {
  return impl_->massive_nodes;
}
const Grid& Solver::grid() const {
  return impl_->g;
}
double Solver::thickness() const {
  return impl_->thickness;
}

Energy Solver::energy() const {
  const Impl& s = *impl_;
  Energy e;
  double ke = 0.0;
  const std::size_t N = s.n_nodes;
  for (std::size_t n = 0; n < N; ++n)
    ke += s.mass[n] * (s.v[0][n] * s.v[0][n] + s.v[1][n] * s.v[1][n] + s.v[2][n] * s.v[2][n]);
  e.kinetic_j = 0.5 * ke;
  e.strain_j = s.strain_energy;
  e.external_work_j = s.work;
  e.dissipated_j = s.dissipated;
  e.total_j = e.kinetic_j + e.strain_j;
  return e;
}

double Solver::energy_error() const {
  const Energy e = energy();
  const double ref = std::max({std::abs(e.external_work_j), impl_->initial_energy, e.total_j});
  if (ref <= 0.0) return 0.0;
  return std::abs(e.total_j + e.dissipated_j - e.external_work_j - impl_->initial_energy) / ref;
}

std::vector<std::string> Solver::effects() const {
  std::vector<std::string> out{"fe"};
  if (impl_->pulse) out.push_back("force_pulse");
  if (impl_->absorbing) out.push_back("absorbing_edges");
  return out;
}

GaugeHandle Solver::locate_gauge(double y, double z, Face face) const {
  const Impl& s = *impl_;
  const Grid& g = s.g;
  GaugeHandle h;
  if (s.sym_y && y < s.mirror_y) {
    y = 2.0 * s.mirror_y - y;
    h.sign_yz = -h.sign_yz;
  }
  if (s.sym_z && z < s.mirror_z) {
    z = 2.0 * s.mirror_z - z;
    h.sign_yz = -h.sign_yz;
  }
  const double ey = (y - g.y0) / g.hy, ez = (z - g.z0) / g.hz;
  const double tol = 1e-9;
  if (ey < -tol || ey > g.ny + tol || ez < -tol || ez > g.nz + tol)
    throw InputError("sensors",
                     fmt::format("gauge at ({:g}, {:g}) m lies outside the FE plate", y, z));
  const int j = std::clamp(static_cast<int>(std::floor(ey)), 0, g.ny - 1);
  const int k = std::clamp(static_cast<int>(std::floor(ez)), 0, g.nz - 1);
  if (g.has_hole() && g.in_hole(j, k))
    throw InputError("sensors",
                     fmt::format("gauge at ({:g}, {:g}) m lies inside the SPH region", y, z));
  const int i = face == Face::top ? 0 : g.nx;
  h.nodes = {g.node(i, j, k), g.node(i, j, k + 1), g.node(i, j + 1, k), g.node(i, j + 1, k + 1)};
  h.eta = std::clamp(ey - j, 0.0, 1.0);
  h.zeta = std::clamp(ez - k, 0.0, 1.0);
  return h;
}

SurfaceStrain Solver::strain(const GaugeHandle& h) const {
  const Impl& s = *impl_;
  const double* uy = s.u[1].data();
  const double* uz = s.u[2].data();
  const auto [n00, n01, n10, n11] = h.nodes;  // (j, k), (j, k+1), (j+1, k), (j+1, k+1)
  const double e = h.eta, z = h.zeta;
  const double dy = 1.0 / s.g.hy, dz = 1.0 / s.g.hz;
  SurfaceStrain out;
  out.eps_yy = ((1 - z) * (uy[n10] - uy[n00]) + z * (uy[n11] - uy[n01])) * dy;
  out.eps_zz = ((1 - e) * (uz[n01] - uz[n00]) + e * (uz[n11] - uz[n10])) * dz;
  const double duy_dz = ((1 - e) * (uy[n01] - uy[n00]) + e * (uy[n11] - uy[n10])) * dz;
  const double duz_dy = ((1 - z) * (uz[n10] - uz[n00]) + z * (uz[n11] - uz[n01])) * dy;
  out.eps_yz = h.sign_yz * 0.5 * (duy_dz + duz_dy);
  return out;
}

SurfaceStrain Solver::surface_strain(double y, double z, Face face) const {
  return strain(locate_gauge(y, z, face));
}

std::array<double, 3> Solver::displacement(std::size_t n) const {
  return {impl_->u[0].at(n), impl_->u[1].at(n), impl_->u[2].at(n)};
}
std::array<double, 3> Solver::velocity(std::size_t n) const {
  return {impl_->v[0].at(n), impl_->v[1].at(n), impl_->v[2].at(n)};
}
double Solver::mass(std::size_t n) const {
  return impl_->mass.at(n);
}

void Solver::set_initial_state(const Field& uf, const Field& vf) {
  Impl& s = *impl_;
  if (s.nsteps > 0) throw InputError("fe::Solver", "set_initial_state after the first step");
  const Grid& g = s.g;
  for (int i = 0; i <= g.nx; ++i)
    for (int j = 0; j <= g.ny; ++j)
      for (int k = 0; k <= g.nz; ++k) {
        const std::size_t n = g.node(i, j, k);
        const auto p = g.position(i, j, k);
        const auto uu = uf ? uf(p[0], p[1], p[2]) : std::array<double, 3>{};
        const auto vv = vf ? vf(p[0], p[1], p[2]) : std::array<double, 3>{};
        for (int d = 0; d < 3; ++d) {
          // Constrained or massless components stay at rest.
          const bool free = s.im[d][n] > 0.0;
          s.u[d][n] = free ? uu[static_cast<std::size_t>(d)] : 0.0;
          s.v[d][n] = free ? vv[static_cast<std::size_t>(d)] : 0.0;
        }
      }
  s.internal_forces();
  s.finish_accelerations(s.ext_prev);
  s.initial_energy = energy().total_j;
}

const std::vector<std::size_t>& Solver::tie_nodes() const {
  return impl_->tie;
}

void Solver::set_coupling_force(std::size_t node, const std::array<double, 3>& f) {
  Impl& s = *impl_;
  if (node >= s.n_nodes)
    throw InputError("fe::Solver", "coupling force on a node that does not exist");
  auto& slot = s.coupling_slot[node];
  if (slot < 0) {
    slot = static_cast<std::ptrdiff_t>(s.coupling.size());
    s.coupling.push_back({node, f});
  } else {
    s.coupling[static_cast<std::size_t>(slot)].f = f;
  }
}

void Solver::clear_coupling_forces() {
  Impl& s = *impl_;
  for (const auto& c : s.coupling) s.coupling_slot[c.node] = -1;
  s.coupling.clear();
}

}  // namespace hvi::sim::fe
