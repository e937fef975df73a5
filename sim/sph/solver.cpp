// SPH solver: setup, neighbour search, the symmetric pair pass and the
// leapfrog. See solver.hpp and docs/sph.md for the formulation.
#include "sim/sph/solver.hpp"

#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>
#include <type_traits>
#include <variant>

#include "core/error.hpp"
#include "sim/models/eos.hpp"
#include "sim/models/failure.hpp"
#include "sim/models/kernel.hpp"
#include "sim/models/strength.hpp"
#include "sim/models/tensor.hpp"
#include "sim/sph/diagnosis.hpp"
#include "sim/sph/limits.hpp"
#include "sim/sph/pair_kernel.hpp"

namespace hvi::sim::sph {
namespace {

using models::Sym6;
using models::XX, models::YY, models::ZZ, models::XY, models::XZ, models::YZ;

// ---- model policies, composed once at setup --------------------------------

struct NoStrengthPolicy {};
struct ElasticPlasticPolicy {
  models::ElasticPlastic m;
};
template <bool Thermal>
struct SteinbergGuinanPolicy {
  models::SteinbergGuinan m;
};

template <class S>
constexpr bool has_strength_v = !std::is_same_v<S, NoStrengthPolicy>;

inline models::StrengthState strength_of(const ElasticPlasticPolicy& s, double, double, double,
                                         double) {
  return models::evaluate(s.m);
}
template <bool T>
inline models::StrengthState strength_of(const SteinbergGuinanPolicy<T>& s, double p, double eta,
                                         double temp, double y_hard) {
  return models::evaluate<T>(s.m, p, eta, temp, y_hard);
}
inline double hardened(const ElasticPlasticPolicy& s, double) {
  return s.m.Y0;
}
template <bool T>
inline double hardened(const SteinbergGuinanPolicy<T>& s, double eps_p) {
  return models::work_hardened_yield(s.m, eps_p);
}

template <class Eos, class Str, class Fail>
struct ModelSet {
  using eos_type = Eos;
  using strength_type = Str;
  using failure_type = Fail;
  std::array<Eos, 2> eos;
  std::array<Str, 2> str;
  std::array<Fail, 2> fail;
};

template <class Eos>
using StrengthVariants =
    std::variant<ModelSet<Eos, NoStrengthPolicy, models::NoFailure>,
                 ModelSet<Eos, NoStrengthPolicy, models::PrincipalStressFailure>,
                 ModelSet<Eos, ElasticPlasticPolicy, models::NoFailure>,
                 ModelSet<Eos, ElasticPlasticPolicy, models::PrincipalStressFailure>,
                 ModelSet<Eos, SteinbergGuinanPolicy<true>, models::NoFailure>,
                 ModelSet<Eos, SteinbergGuinanPolicy<true>, models::PrincipalStressFailure>,
                 ModelSet<Eos, SteinbergGuinanPolicy<false>, models::NoFailure>,
                 ModelSet<Eos, SteinbergGuinanPolicy<false>, models::PrincipalStressFailure>>;

template <class... A, class... B>
std::variant<A..., B...> concat_variant(std::variant<A...>*, std::variant<B...>*);
using AnyModels =
    decltype(concat_variant(static_cast<StrengthVariants<models::MieGruneisen>*>(nullptr),
                            static_cast<StrengthVariants<models::LinearEos>*>(nullptr)));

template <class T>
struct Tag {
  using type = T;
};

template <class Eos, class Str, class Fail>
AnyModels make_set(const Scene& sc) {
  ModelSet<Eos, Str, Fail> set;
  const Material* mats[2] = {&sc.projectile.material, &sc.target.material};
  for (int k = 0; k < 2; ++k) {
    const Material& m = *mats[k];
    if constexpr (std::is_same_v<Eos, models::MieGruneisen>)
      set.eos[k] = models::mie_gruneisen(m);
    else
      set.eos[k] = models::linear_eos(m);
    if constexpr (std::is_same_v<Str, ElasticPlasticPolicy>)
      set.str[k].m = models::elastic_plastic(m);
    else if constexpr (!std::is_same_v<Str, NoStrengthPolicy>)
      set.str[k].m = models::steinberg_guinan(m);
    if constexpr (std::is_same_v<Fail, models::PrincipalStressFailure>)
      set.fail[k] = models::principal_stress_failure(m);
  }
  return set;
}

template <class Eos, class Str>
AnyModels pick_failure(const Scene& sc) {
  if (sc.physics.failure == FailureKind::principal_stress)
    return make_set<Eos, Str, models::PrincipalStressFailure>(sc);
  return make_set<Eos, Str, models::NoFailure>(sc);
}
template <class Eos>
AnyModels pick_strength(const Scene& sc) {
  switch (sc.physics.strength) {
    case StrengthKind::none:
      return pick_failure<Eos, NoStrengthPolicy>(sc);
    case StrengthKind::elastic_plastic:
      return pick_failure<Eos, ElasticPlasticPolicy>(sc);
    case StrengthKind::steinberg_guinan:
      break;
  }
  if (sc.physics.thermal) return pick_failure<Eos, SteinbergGuinanPolicy<true>>(sc);
  return pick_failure<Eos, SteinbergGuinanPolicy<false>>(sc);
}
AnyModels pick_models(const Scene& sc) {
  if (sc.physics.eos == EosKind::shock) return pick_strength<models::MieGruneisen>(sc);
  return pick_strength<models::LinearEos>(sc);
}

// ---- geometry helpers ------------------------------------------------------

// Mirror planes along one lateral axis. Images of a coordinate u: mirror
// u' = 2 lo - u (or 2 hi - u), and for two planes (a column) the periodic
// sequence of mirrors and translations by 2 (hi - lo).
struct Axis {
  bool lo_on = false, hi_on = false;
  double lo = 0.0, hi = 0.0;
  bool any() const { return lo_on || hi_on; }
};
struct Image {
  double sign;    // +1 translation, -1 mirror
  double offset;  // u' = sign * u + offset
};

// Appends the images of u that fall within reach of the modelled interval.
inline int axis_images(const Axis& a, double u, double reach, Image* out) {
  int n = 0;
  out[n++] = {1.0, 0.0};  // identity first
  if (a.lo_on && a.hi_on) {
    const double w = a.hi - a.lo;
    const int kmax = static_cast<int>(std::ceil(reach / (2.0 * w))) + 1;
    for (int k = -kmax; k <= kmax && n < 16; ++k) {
      const double t = 2.0 * k * w;
      if (k != 0) {
        const double v = u + t;
        if (v > a.lo - reach && v < a.hi + reach) out[n++] = {1.0, t};
      }
      const double m = 2.0 * a.lo - u + t;
      if (m > a.lo - reach && m < a.hi + reach && n < 16) out[n++] = {-1.0, 2.0 * a.lo + t};
    }
  } else if (a.lo_on) {
    if (u - a.lo < reach) out[n++] = {-1.0, 2.0 * a.lo};
  } else if (a.hi_on) {
    if (a.hi - u < reach) out[n++] = {-1.0, 2.0 * a.hi};
  }
  return n;
}

// Reflects a particle that crossed a plane back into the model.
inline void keep_inside(const Axis& a, double& u, double& v) {
  if (a.lo_on && u < a.lo) {
    u = 2.0 * a.lo - u;
    v = -v;
  }
  if (a.hi_on && u > a.hi) {
    u = 2.0 * a.hi - u;
    v = -v;
  }
}

void radix_sort(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& ids, int bits,
                std::vector<std::uint64_t>& tk, std::vector<std::uint32_t>& ti) {
  constexpr int R = 11;
  constexpr std::size_t B = std::size_t{1} << R;
  const std::size_t n = keys.size();
  tk.resize(n);
  ti.resize(n);
  std::vector<std::size_t> count(B);
  for (int shift = 0; shift < bits; shift += R) {
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t i = 0; i < n; ++i) ++count[(keys[i] >> shift) & (B - 1)];
    std::size_t sum = 0;
    for (auto& c : count) {
      const std::size_t t = c;
      c = sum;
      sum += t;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t d = count[(keys[i] >> shift) & (B - 1)]++;
      tk[d] = keys[i];
      ti[d] = ids[i];
    }
    keys.swap(tk);
    ids.swap(ti);
  }
}

std::string fmt_g(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

// ============================================================================

class Solver::Impl {
 public:
  Impl(const Scene& scene, const SolverOptions& options);

  // Scene and parameters.
  Scene scene;
  SolverOptions opt;
  AnyModels models;
  double dx = 0.0, h = 0.0, cfl = 0.3;
  double alpha = 1.0, beta = 2.0, eps_as = 0.0, eps_xsph = 0.0;
  bool xsph = false;
  double inv_w_dx = 0.0;  // 1 / W(dx) for the artificial stress
  std::array<double, 2> T0{}, cv{};
  double front_x = 0.0, back_x = 0.0;
  Axis ay, az;
  int threads = 1;

  // State.
  Particles P;
  std::vector<double> y_hard;  // work-hardened yield factor
  // Failure state: 0 intact, 1 cracked (normal in crack_n, 3 per particle),
  // 2 bulk failure (models/failure.hpp).
  std::vector<std::uint8_t> fmode;
  std::vector<double> crack_n;
  bool crack_response = true;
  std::vector<double> ax, ay_, az_, drho, de;  // rates
  std::array<std::vector<double>, 6> sdot;
  std::vector<double> xs_x, xs_y, xs_z;  // XSPH velocity correction
  std::vector<double> dt_signal;         // per-particle signal speed for the CFL step
  double t = 0.0;
  std::size_t nsteps = 0;
  double dt_stable = 0.0;

  // Predicted state used by the pair pass (per particle).
  std::vector<double> pvx, pvy, pvz, prho, pc, pG;
  std::array<std::vector<double>, 6> psig, pR, pS;
  std::vector<double> L;  // 9 per particle, last velocity gradient

  // Ghosts.
  std::vector<std::uint32_t> g_src;
  std::vector<double> g_x, g_y, g_z, g_sy, g_oy, g_sz, g_oz;

  // Cells (sorted slots).
  std::vector<std::uint64_t> keys, tk;
  std::vector<std::uint32_t> order, ti;
  std::vector<std::uint64_t> cell_key;
  std::vector<std::uint32_t> cell_start;
  // Dense grid (the usual case): first slot of every cell of the bounding box,
  // so that a row of cells is one O(1) range. Sparse (a debris cloud spread far
  // beyond the particle count): binary search in cell_key.
  bool dense = false;
  std::vector<std::uint32_t> grid_first;
  double bx = 0.0, by = 0.0, bz = 0.0, cs = 0.0;
  std::uint64_t ncx = 1, ncy = 1, ncz = 1;
  std::vector<double> sx, sy, sz;  // sorted positions
  // Neighbour data per sorted slot (structure of arrays, see pair_kernel.hpp).
  std::vector<double> svx, svy, svz, sm, srho, ssnd, svol;
  std::array<std::vector<double>, 9> sa;  // 6 (sigma / rho^2) or 9 (C, kernel correction)
  std::array<std::vector<double>, 6> sr;
  std::vector<std::uint8_t> sghost;
  // Kernel-gradient correction (physics.kernel_correction): kernel moments M
  // and B = M^-1 (eigenvalues of M floored), 6 per particle, symmetric.
  bool kernel_correction = false;
  std::vector<double> kmom, kinv;
  // Stencil rows of the moments pass, reused by the pair pass after it.
  std::vector<std::pair<std::size_t, std::size_t>> row_cache;
  std::vector<std::uint8_t> row_count;
  bool rows_cached = false;
  std::vector<std::uint32_t> cursor;
  std::vector<detail::Scratch> nb_lists;  // per thread, neighbour lists

  // FE tie.
  std::vector<std::size_t> driven;
  std::vector<std::uint8_t> is_driven;  // per particle: in `driven`
  bool driven_active = false;
  double boundary_work = 0.0;

  // --- setup
  void build_particles();
  void add_particle(double x, double y, double z, double vx, double vy, double vz, int mat);

  // --- step pieces
  std::array<double, 3> crack_direction(std::size_t i) const {
    return {crack_n[3 * i], crack_n[3 * i + 1], crack_n[3 * i + 2]};
  }
  // The crack turns with the material: dn/dt = W n, W the spin of the last
  // velocity gradient, then renormalised.
  void rotate_crack(std::size_t i, double dt) {
    const double* g = &L[9 * i];
    double* n = &crack_n[3 * i];
    double r[3];
    for (int a = 0; a < 3; ++a) {
      r[a] = n[a];
      for (int c = 0; c < 3; ++c) r[a] += dt * 0.5 * (g[3 * a + c] - g[3 * c + a]) * n[c];
    }
    const double inv = 1.0 / std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    for (int a = 0; a < 3; ++a) n[a] = r[a] * inv;
  }
  template <class M>
  void predict(const M& m, double half);
  template <class M>
  void finish(const M& m, double half);
  template <class M>
  void evaluate(const M& m, double half);
  void build_ghosts();
  void build_cells();
  template <bool Str>
  void pack();
  template <bool Str, bool AS, bool XS, bool KC>
  void pair_pass();
  template <bool AS, bool XS>
  void pair_pass_corrected();
  template <bool Str, bool AS, bool XS>
  void rates_pass();
  detail::PassContext pass_context();
  void correct_kernel();
  void half_kick(double half, bool with_s);
  void drift(double dt);
  void check_state() const;
  [[noreturn]] void fail_particle(std::size_t i, const char* what, double v) const;
  // Not finite if any of them is (or if they overflow): the quick test of check_state.
  double sum_of_state(std::size_t i) const {
    return P.x[i] + P.y[i] + P.z[i] + P.vx[i] + P.vy[i] + P.vz[i] + P.e[i] + P.p[i] + P.s[0][i] +
           P.s[1][i] + P.s[2][i] + P.s[3][i] + P.s[4][i] + P.s[5][i];
  }
  std::size_t nslots() const { return P.size() + g_src.size(); }
  // The cell list as the passes and sample() look it up (pair_kernel.hpp).
  detail::CellGrid grid() const;
};

// ---- setup -----------------------------------------------------------------

void Solver::Impl::add_particle(double x, double y, double z, double vx, double vy, double vz,
                                int mat) {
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
  P.material.push_back(static_cast<std::uint8_t>(mat));
  P.x0.push_back(x);
  P.y0.push_back(y);
  P.z0.push_back(z);
}

void Solver::Impl::build_particles() {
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
    const double shift = (front_x - opt.gap_spacings * dx - xmax) / dir[0];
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
            driven.push_back(P.size());
          add_particle(x, y, z, 0.0, 0.0, 0.0, 1);
        }
  }
}

Solver::Impl::Impl(const Scene& sc, const SolverOptions& options)
    : scene(sc), opt(options), models(pick_models(sc)) {
  const auto& res = sc.resolution;
  if (!(res.sph_spacing_m > 0) || !std::isfinite(res.sph_spacing_m))
    throw InputError("resolution.sph_spacing_m", "must be positive");
  if (!kSmoothingRatio.contains(res.smoothing_ratio))
    throw InputError("resolution.smoothing_ratio", "must be in " + kSmoothingRatio.str());
  if (!(sc.time.cfl > 0 && sc.time.cfl <= 1.0)) throw InputError("time.cfl", "must be in (0, 1]");
  if (!(sc.target.thickness_m > 0)) throw InputError("target.thickness_m", "must be positive");
  if (sc.projectile.shape == Shape::sphere && !(sc.projectile.diameter_m > 0))
    throw InputError("projectile.diameter_m", "must be positive for a sphere");
  if (sc.projectile.shape == Shape::slab && !(sc.projectile.thickness_m > 0))
    throw InputError("projectile.thickness_m", "must be positive for a slab");
  if (!(opt.gap_spacings >= 0)) throw InputError("gap_spacings", "must be >= 0");
  dx = res.sph_spacing_m;
  h = res.smoothing_ratio * dx;
  cfl = sc.time.cfl;
  alpha = sc.physics.viscosity_alpha;
  beta = sc.physics.viscosity_beta;
  eps_as = sc.physics.artificial_stress;
  kernel_correction = sc.physics.kernel_correction;
  if (kernel_correction && sc.physics.strength == StrengthKind::none)
    throw InputError("physics.kernel_correction", "needs a strength model (physics.strength)");
  xsph = sc.physics.xsph;
  eps_xsph = sc.physics.xsph_epsilon;
  inv_w_dx = 1.0 / models::CubicSpline3D{h}.w(dx);
  const Material* mats[2] = {&sc.projectile.material, &sc.target.material};
  for (int k = 0; k < 2; ++k) {
    T0[static_cast<std::size_t>(k)] = mats[k]->reference_temperature_k;
    cv[static_cast<std::size_t>(k)] =
        mats[k]->specific_heat_j_kg_k > 0 ? mats[k]->specific_heat_j_kg_k : 1.0;
  }
  build_particles();
  is_driven.assign(P.size(), 0);
  for (std::size_t i : driven) is_driven[i] = 1;
  // Below ~8k particles a step is shorter than the cost of waking threads.
  threads = opt.threads > 0
                ? opt.threads
                : std::clamp(static_cast<int>(P.size() / 8000), 1, omp_get_max_threads());
  const std::size_t n = P.size();
  y_hard.assign(n, 0.0);
  fmode.assign(n, 0);
  crack_n.assign(3 * n, 0.0);
  crack_response = opt.failure_response == models::FailureResponse::crack;
  std::visit(
      [&](const auto& m) {
        using Str = typename std::decay_t<decltype(m)>::strength_type;
        if constexpr (has_strength_v<Str>)
          for (std::size_t i = 0; i < n; ++i) y_hard[i] = hardened(m.str[P.material[i]], 0.0);
      },
      models);
  for (auto* v : {&ax, &ay_, &az_, &drho, &de, &xs_x, &xs_y, &xs_z, &dt_signal, &pvx, &pvy, &pvz,
                  &prho, &pc, &pG})
    v->assign(n, 0.0);
  for (int k = 0; k < 6; ++k) {
    sdot[k].assign(n, 0.0);
    psig[k].assign(n, 0.0);
    pR[k].assign(n, 0.0);
    pS[k].assign(n, 0.0);
  }
  L.assign(9 * n, 0.0);
  nb_lists.resize(static_cast<std::size_t>(threads));
  std::visit([&](const auto& m) { evaluate(m, 0.0); }, models);
}

// ---- neighbour search ------------------------------------------------------

void Solver::Impl::build_ghosts() {
  g_src.clear();
  for (auto* v : {&g_x, &g_y, &g_z, &g_sy, &g_oy, &g_sz, &g_oz}) v->clear();
  if (!ay.any() && !az.any()) return;
  const double reach = 2.0 * h;
  Image iy[16], iz[16];
  const std::size_t n = P.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int ny = axis_images(ay, P.y[i], reach, iy);
    const int nz = axis_images(az, P.z[i], reach, iz);
    if (ny == 1 && nz == 1) continue;
    for (int a = 0; a < ny; ++a)
      for (int b = 0; b < nz; ++b) {
        if (a == 0 && b == 0) continue;
        g_src.push_back(static_cast<std::uint32_t>(i));
        g_x.push_back(P.x[i]);
        g_y.push_back(iy[a].sign * P.y[i] + iy[a].offset);
        g_z.push_back(iz[b].sign * P.z[i] + iz[b].offset);
        g_sy.push_back(iy[a].sign);
        g_oy.push_back(iy[a].offset);
        g_sz.push_back(iz[b].sign);
        g_oz.push_back(iz[b].offset);
      }
  }
}

void Solver::Impl::build_cells() {
  const std::size_t n = P.size(), ns = nslots();
  auto X = [&](std::size_t s) { return s < n ? P.x[s] : g_x[s - n]; };
  auto Y = [&](std::size_t s) { return s < n ? P.y[s] : g_y[s - n]; };
  auto Z = [&](std::size_t s) { return s < n ? P.z[s] : g_z[s - n]; };
  double x0 = X(0), x1 = x0, y0 = Y(0), y1 = y0, z0 = Z(0), z1 = z0;
  for (std::size_t s = 1; s < ns; ++s) {
    x0 = std::min(x0, X(s)), x1 = std::max(x1, X(s));
    y0 = std::min(y0, Y(s)), y1 = std::max(y1, Y(s));
    z0 = std::min(z0, Z(s)), z1 = std::max(z1, Z(s));
  }
  cs = h;  // cell = h: the 2h support spans +-2 cells
  bx = x0, by = y0, bz = z0;
  const double lim = 1u << 20;
  const double ex = (x1 - x0) / cs, ey = (y1 - y0) / cs, ez = (z1 - z0) / cs;
  if (!(ex < lim && ey < lim && ez < lim)) {
    // Name the particle farthest from the projectile's starting centre.
    std::size_t worst = 0;
    double dmax = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = std::abs(P.x[i]) + std::abs(P.y[i]) + std::abs(P.z[i]);
      if (!(d <= dmax)) dmax = d, worst = i;
    }
    fail_particle(worst, "position (escaped the domain)", dmax);
  }
  ncx = static_cast<std::uint64_t>(ex) + 1;
  ncy = static_cast<std::uint64_t>(ey) + 1;
  ncz = static_cast<std::uint64_t>(ez) + 1;
  keys.resize(ns);
  order.resize(ns);
  const detail::CellGrid g = grid();
  for (std::size_t s = 0; s < ns; ++s) {
    const auto cx = static_cast<std::uint64_t>((X(s) - x0) / cs);
    const auto cy = static_cast<std::uint64_t>((Y(s) - y0) / cs);
    const auto cz = static_cast<std::uint64_t>((Z(s) - z0) / cs);
    keys[s] = g.key_of(static_cast<std::int64_t>(std::min(cx, ncx - 1)),
                       static_cast<std::int64_t>(std::min(cy, ncy - 1)),
                       static_cast<std::int64_t>(std::min(cz, ncz - 1)));
    order[s] = static_cast<std::uint32_t>(s);
  }
  const std::uint64_t ncell = ncx * ncy * ncz;
  dense = ncell <= 8 * static_cast<std::uint64_t>(ns) + 65536;
  if (dense) {
    // Counting sort, O(N + cells); stable, so the order is deterministic.
    grid_first.assign(ncell + 1, 0);
    for (std::size_t s2 = 0; s2 < ns; ++s2) ++grid_first[keys[s2] + 1];
    for (std::uint64_t c = 0; c < ncell; ++c) grid_first[c + 1] += grid_first[c];
    tk.resize(ns);
    ti.resize(ns);
    std::vector<std::uint32_t>& pos = cursor;
    pos.assign(grid_first.begin(), grid_first.end() - 1);
    for (std::size_t s2 = 0; s2 < ns; ++s2) {
      const std::uint32_t d = pos[keys[s2]]++;
      tk[d] = keys[s2];
      ti[d] = order[s2];
    }
    keys.swap(tk);
    order.swap(ti);
  } else {
    const int bits = static_cast<int>(std::bit_width(ncell));
    radix_sort(keys, order, bits, tk, ti);
  }
  cell_key.clear();
  cell_start.clear();
  for (std::size_t k = 0; k < ns; ++k)
    if (k == 0 || keys[k] != keys[k - 1]) {
      cell_key.push_back(keys[k]);
      cell_start.push_back(static_cast<std::uint32_t>(k));
    }
  cell_start.push_back(static_cast<std::uint32_t>(ns));
  sx.resize(ns);
  sy.resize(ns);
  sz.resize(ns);
  sghost.resize(ns);
  for (std::size_t k = 0; k < ns; ++k) {
    const std::size_t s = order[k];
    sx[k] = X(s);
    sy[k] = Y(s);
    sz[k] = Z(s);
    sghost[k] = s >= n;
  }
}

template <bool Str>
void Solver::Impl::pack() {
  const std::size_t n = P.size(), ns = nslots();
  for (auto* v : {&svx, &svy, &svz, &sm, &srho, &ssnd, &svol}) v->resize(ns);
  for (int c = 0; c < (Str ? 6 : 1); ++c) sa[c].resize(ns), sr[c].resize(ns);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t k = 0; k < ns; ++k) {
    const std::size_t s = order[k];
    const std::size_t i = s < n ? s : g_src[s - n];
    double fy = 1.0, fz = 1.0;
    if (s >= n) fy = g_sy[s - n], fz = g_sz[s - n];
    svx[k] = pvx[i];
    svy[k] = fy * pvy[i];
    svz[k] = fz * pvz[i];
    sm[k] = P.mass[i];
    const double rho = prho[i];
    srho[k] = rho;
    ssnd[k] = pc[i];
    svol[k] = P.mass[i] / rho;
    const double ir2 = 1.0 / (rho * rho);
    if constexpr (Str) {
      const double f[6] = {1.0, 1.0, 1.0, fy, fz, fy * fz};
      for (int c = 0; c < 6; ++c) {
        sa[c][k] = f[c] * psig[c][i] * ir2;
        sr[c][k] = f[c] * pR[c][i];
      }
    } else {
      sa[0][k] = psig[0][i] * ir2;
      sr[0][k] = pR[0][i];
    }
  }
}

// ---- pair pass -------------------------------------------------------------

// Gather over the occupied cells (pair_kernel.hpp). Every particle's rates are
// written by one thread only, so the schedule can be dynamic (a loaded machine
// deschedules threads unevenly) and the results still do not depend on it.
detail::CellGrid Solver::Impl::grid() const {
  detail::CellGrid g{};
  g.dense = dense;
  g.grid_first = grid_first.data();
  g.cell_key = cell_key.data();
  g.cell_start = cell_start.data();
  g.ncells = cell_key.size();
  g.ncx = static_cast<std::int64_t>(ncx);
  g.ncy = static_cast<std::int64_t>(ncy);
  g.ncz = static_cast<std::int64_t>(ncz);
  return g;
}

detail::PassContext Solver::Impl::pass_context() {
  detail::PassContext ctx{};
  ctx.n = P.size();
  auto& d = ctx.d;
  d.x = sx.data(), d.y = sy.data(), d.z = sz.data();
  d.vx = svx.data(), d.vy = svy.data(), d.vz = svz.data();
  d.m = sm.data(), d.rho = srho.data(), d.c = ssnd.data(), d.vol = svol.data();
  for (int c = 0; c < 9; ++c) d.a[c] = sa[c].empty() ? nullptr : sa[c].data();
  for (int c = 0; c < 6; ++c) d.r[c] = sr[c].empty() ? nullptr : sr[c].data();
  d.ghost = sghost.data();
  d.order = order.data();
  auto& g = ctx.g;
  g = grid();
  if (kernel_correction) {
    g.row_cache = row_cache.data();
    g.row_count = row_count.data();
    g.rows_valid = rows_cached;
  }
  auto& k = ctx.k;
  detail::set_kernel_constants(k, h);
  k.alpha = alpha, k.beta = beta, k.inv_w_dx = inv_w_dx;
  auto& o = ctx.out;
  o.drho = drho.data(), o.ax = ax.data(), o.ay = ay_.data(), o.az = az_.data();
  o.de = de.data(), o.L = L.data();
  o.xs_x = xs_x.data(), o.xs_y = xs_y.data(), o.xs_z = xs_z.data();
  o.signal = dt_signal.data(), o.eps_xsph = eps_xsph;
  return ctx;
}

template <bool Str, bool AS, bool XS, bool KC>
void Solver::Impl::pair_pass() {
  const std::size_t nc = cell_key.size();
  const detail::PassContext ctx = pass_context();
  const bool simd = detail::have_avx2();
#pragma omp parallel num_threads(threads)
  {
    auto& nb = nb_lists[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 32)
    for (std::size_t c = 0; c < nc; ++c) {
      if (simd)
        detail::gather_cell_avx2<Str, AS, XS, KC>(ctx, c, nb);
      else
        detail::gather_cell_base<Str, AS, XS, KC>(ctx, c, nb);
    }
  }
}

// The pair pass the scene names: corrected (strength models only) or plain.
template <bool Str, bool AS, bool XS>
void Solver::Impl::rates_pass() {
  if constexpr (Str) {
    if (kernel_correction) return pair_pass_corrected<AS, XS>();
  }
  pair_pass<Str, AS, XS, false>();
}

// The corrected pass (strength models only): kernel moments, B, C = sigma /
// rho^2 B per slot, the pair pass, then L <- L B and drho = -rho tr(L B), so
// that the density follows the same corrected divergence whose pressure work
// the pair forces do (energy stays conserved through de).
template <bool AS, bool XS>
void Solver::Impl::pair_pass_corrected() {
  correct_kernel();
  pair_pass<true, AS, XS, true>();
  rows_cached = false;
  const std::size_t n = P.size();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double* b = &kinv[6 * i];
    const double B[9] = {b[0], b[3], b[4], b[3], b[1], b[5], b[4], b[5], b[2]};
    double* l = &L[9 * i];
    double c[9];
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q)
        c[3 * r + q] = l[3 * r] * B[q] + l[3 * r + 1] * B[3 + q] + l[3 * r + 2] * B[6 + q];
    for (int k = 0; k < 9; ++k) l[k] = c[k];
    drho[i] = -prho[i] * (c[0] + c[4] + c[8]);
  }
}

// Kernel moments M_i, B_i = M_i^-1 with the eigenvalues of M floored at
// kMomentFloor (a particle with few neighbours -- a corner, a fragment -- would
// otherwise amplify its stress without bound; B is then at most 1/floor), and
// the slots' C = (sigma / rho^2) B, mirrored for ghosts like a tensor.
void Solver::Impl::correct_kernel() {
  constexpr double kMomentFloor = 0.6;
  const std::size_t n = P.size(), ns = nslots(), nc = cell_key.size();
  kmom.assign(6 * n, 0.0);
  kinv.resize(6 * n);
  row_cache.resize(25 * nc);
  row_count.resize(nc);
  rows_cached = false;
  {
    const detail::PassContext ctx = pass_context();
    const bool simd = detail::have_avx2();
    double* out = kmom.data();
#pragma omp parallel num_threads(threads)
    {
      auto& nb = nb_lists[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 32)
      for (std::size_t c = 0; c < nc; ++c) {
        if (simd)
          detail::moments_cell_avx2(ctx, c, nb, out);
        else
          detail::moments_cell_base(ctx, c, nb, out);
      }
    }
  }
  rows_cached = true;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double* b = &kinv[6 * i];
    // A driven particle's kernel is cut by the tie, not by a free face: the FE
    // beyond carries the stiffness its missing neighbours would.
    if (driven_active && is_driven[i]) {
      b[0] = b[1] = b[2] = 1.0, b[3] = b[4] = b[5] = 0.0;
      continue;
    }
    const double* m = &kmom[6 * i];
    Eigen::Matrix3d M;
    M << m[0], m[3], m[4], m[3], m[1], m[5], m[4], m[5], m[2];
    // Gershgorin: every eigenvalue is above the floor (the bulk, most
    // particles) -> the plain inverse; otherwise clamp in the eigenbasis.
    const bool above = m[0] - std::abs(m[3]) - std::abs(m[4]) >= kMomentFloor &&
                       m[1] - std::abs(m[3]) - std::abs(m[5]) >= kMomentFloor &&
                       m[2] - std::abs(m[4]) - std::abs(m[5]) >= kMomentFloor;
    Eigen::Matrix3d B;
    if (above) {
      B = M.inverse();
    } else {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(M);
      const Eigen::Vector3d inv = es.eigenvalues().cwiseMax(kMomentFloor).cwiseInverse();
      B = es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
    }
    b[0] = B(0, 0), b[1] = B(1, 1), b[2] = B(2, 2), b[3] = B(0, 1), b[4] = B(0, 2), b[5] = B(1, 2);
  }
  for (int c = 0; c < 9; ++c) sa[c].resize(ns);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t k = 0; k < ns; ++k) {
    const std::size_t s = order[k];
    const std::size_t i = s < n ? s : g_src[s - n];
    const double f[3] = {1.0, s >= n ? g_sy[s - n] : 1.0, s >= n ? g_sz[s - n] : 1.0};
    const double ir2 = 1.0 / (prho[i] * prho[i]);
    const double A[9] = {psig[XX][i], psig[XY][i], psig[XZ][i], psig[XY][i], psig[YY][i],
                         psig[YZ][i], psig[XZ][i], psig[YZ][i], psig[ZZ][i]};
    const double* b = &kinv[6 * i];
    const double B[9] = {b[0], b[3], b[4], b[3], b[1], b[5], b[4], b[5], b[2]};
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q)
        sa[3 * r + q][k] = f[r] * f[q] * ir2 *
                           (A[3 * r] * B[q] + A[3 * r + 1] * B[3 + q] + A[3 * r + 2] * B[6 + q]);
  }
}

// ---- constitutive update ----------------------------------------------------

// The state the pair pass sees: v, rho, e, s advanced by `half` with the last
// rates (half = dt/2: the predicted end-of-step state; 0 at setup).
template <class M>
void Solver::Impl::predict(const M& m, double half) {
  using Str = typename M::strength_type;
  constexpr bool kStr = has_strength_v<Str>;
  const std::size_t n = P.size();
  const bool as = eps_as > 0;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const int mat = P.material[i];
    // Driven particles move as the FE says: no predicted kick of their own.
    const bool drv = driven_active && is_driven[i];
    const double hk = drv ? 0.0 : half;
    pvx[i] = P.vx[i] + hk * ax[i];
    pvy[i] = P.vy[i] + hk * ay_[i];
    pvz[i] = P.vz[i] + hk * az_[i];
    const double rho = P.rho[i] + half * drho[i];
    const double e = P.e[i] + half * de[i];
    prho[i] = rho;
    const auto st = models::evaluate(m.eos[mat], rho, e);
    double p = st.p;
    const bool bulk = fmode[i] == 2;
    double c2 = st.c2;
    Sym6 sig{};
    if constexpr (kStr) {
      Sym6 s;
      for (int k = 0; k < 6; ++k) s[k] = P.s[k][i] + half * sdot[k][i];
      const double temp = T0[mat] + e / cv[mat];
      const auto gy = strength_of(m.str[mat], p, rho / m.eos[mat].rho0, temp, y_hard[i]);
      if (bulk) {
        s = Sym6{};
      } else {
        models::radial_return(s, gy.Y, gy.G);
      }
      pG[i] = bulk ? 0.0 : gy.G;
      c2 += 4.0 * pG[i] / (3.0 * rho);
      sig = s;
    }
    if (bulk) p = std::max(p, 0.0);
    sig[XX] -= p, sig[YY] -= p, sig[ZZ] -= p;
    if constexpr (kStr) {
      if (fmode[i] == 1) sig = models::through_crack(sig, crack_direction(i));
      const double q = models::trace(sig) / 3.0;
      for (int k = 0; k < 6; ++k) pS[k][i] = sig[k] - (k < 3 ? q : 0.0);
    }
    pc[i] = std::sqrt(c2);
    if constexpr (kStr) {
      for (int k = 0; k < 6; ++k) psig[k][i] = sig[k];
    } else {
      psig[0][i] = -p;
    }
    // Artificial stress (Gray, Monaghan & Swift 2001): R = -eps sum over the
    // tensile principal stresses of sigma'/rho^2 along their directions.
    if (as) {
      const double ir2 = 1.0 / (rho * rho);
      if constexpr (kStr) {
        Eigen::Matrix3d S;
        S << sig[XX], sig[XY], sig[XZ], sig[XY], sig[YY], sig[YZ], sig[XZ], sig[YZ], sig[ZZ];
        double R[6] = {0, 0, 0, 0, 0, 0};
        // Cheap reject: no tension anywhere (Gershgorin).
        const double g = std::max({sig[XX] + std::abs(sig[XY]) + std::abs(sig[XZ]),
                                   sig[YY] + std::abs(sig[XY]) + std::abs(sig[YZ]),
                                   sig[ZZ] + std::abs(sig[XZ]) + std::abs(sig[YZ])});
        if (g > 0.0) {
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
          es.computeDirect(S);
          const auto& ev = es.eigenvalues();
          const auto& Q = es.eigenvectors();
          for (int k = 0; k < 3; ++k) {
            if (ev[k] <= 0.0) continue;
            const double rk = -eps_as * ev[k] * ir2;
            R[XX] += rk * Q(0, k) * Q(0, k);
            R[YY] += rk * Q(1, k) * Q(1, k);
            R[ZZ] += rk * Q(2, k) * Q(2, k);
            R[XY] += rk * Q(0, k) * Q(1, k);
            R[XZ] += rk * Q(0, k) * Q(2, k);
            R[YZ] += rk * Q(1, k) * Q(2, k);
          }
        }
        for (int k = 0; k < 6; ++k) pR[k][i] = R[k];
      } else {
        pR[0][i] = p < 0.0 ? eps_as * p * ir2 : 0.0;
      }
    }
  }
}

// End of step: v, rho, e, s advanced by the second half with the new rates,
// then EOS, strength (radial return, hardening) and failure.
template <class M>
void Solver::Impl::finish(const M& m, double half) {
  using Str = typename M::strength_type;
  using Fail = typename M::failure_type;
  constexpr bool kStr = has_strength_v<Str>;
  constexpr bool kFail = !std::is_same_v<Fail, models::NoFailure>;
  const std::size_t n = P.size();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const int mat = P.material[i];
    if (!driven_active || !is_driven[i]) {
      P.vx[i] += half * ax[i];
      P.vy[i] += half * ay_[i];
      P.vz[i] += half * az_[i];
    }
    P.rho[i] += half * drho[i];
    P.e[i] += half * de[i];
    const double rho = P.rho[i], e = P.e[i];
    const auto st = models::evaluate(m.eos[mat], rho, e);
    double p = st.p;
    const double temp = T0[mat] + e / cv[mat];
    P.temperature[i] = temp;
    Sym6 s{};
    if constexpr (kStr) {
      for (int k = 0; k < 6; ++k) s[k] = P.s[k][i] + half * sdot[k][i];
      if (fmode[i] != 2) {
        const auto gy = strength_of(m.str[mat], p, rho / m.eos[mat].rho0, temp, y_hard[i]);
        const double dep = models::radial_return(s, gy.Y, gy.G);
        if (dep > 0.0) {
          P.eps_p[i] += dep;
          y_hard[i] = hardened(m.str[mat], P.eps_p[i]);
        }
      }
    }
    if constexpr (kFail) {
      if (fmode[i] != 2) {
        Sym6 sig = s;
        sig[XX] -= p, sig[YY] -= p, sig[ZZ] -= p;
        if (fmode[i] == 1) {
          rotate_crack(i, 2.0 * half);
          sig = models::through_crack(sig, crack_direction(i));
        }
        if (models::fails(m.fail[mat], sig)) {
          P.damage[i] = 1.0;
          // A fluid (no strength model) carries an isotropic stress only: a
          // crack in it is bulk failure.
          if (kStr && crack_response && fmode[i] == 0) {
            fmode[i] = 1;
            const auto nv = models::max_principal_direction(sig);
            for (int k = 0; k < 3; ++k) crack_n[3 * i + k] = nv[k];
            sig = models::through_crack(sig, nv);
          } else {
            fmode[i] = 2;
          }
        }
        if (fmode[i] == 1) {
          p = -models::trace(sig) / 3.0;
          for (int k = 0; k < 6; ++k) s[k] = sig[k] + (k < 3 ? p : 0.0);
        }
      }
    }
    if (fmode[i] == 2) {
      s = Sym6{};
      p = std::max(p, 0.0);
    }
    if constexpr (kStr)
      for (int k = 0; k < 6; ++k) P.s[k][i] = s[k];
    P.p[i] = p;
  }
}

// Rates at the current positions and the state predicted `half` ahead.
template <class M>
void Solver::Impl::evaluate(const M& m, double half) {
  using Str = typename M::strength_type;
  constexpr bool kStr = has_strength_v<Str>;
  predict(m, half);
  build_ghosts();
  build_cells();
  pack<kStr>();
  const bool as = eps_as > 0;
  if (as && xsph)
    rates_pass<kStr, true, true>();
  else if (as)
    rates_pass<kStr, true, false>();
  else if (xsph)
    rates_pass<kStr, false, true>();
  else
    rates_pass<kStr, false, false>();
  if constexpr (kStr) {
    const std::size_t n = P.size();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      Sym6 s;
      for (int k = 0; k < 6; ++k) s[k] = pS[k][i];
      const Sym6 r = models::jaumann_rate(s, &L[9 * i], pG[i]);
      for (int k = 0; k < 6; ++k) sdot[k][i] = r[k];
    }
  }
  double smax = 0.0;
  for (double v : dt_signal) smax = std::max(smax, v);
  dt_stable = smax > 0 ? cfl * h / smax : std::numeric_limits<double>::infinity();
}

// ---- time stepping ----------------------------------------------------------

void Solver::Impl::half_kick(double half, bool with_s) {
  const std::size_t n = P.size();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!driven_active || !is_driven[i]) {
      P.vx[i] += half * ax[i];
      P.vy[i] += half * ay_[i];
      P.vz[i] += half * az_[i];
    }
    P.rho[i] += half * drho[i];
    P.e[i] += half * de[i];
    if (with_s)
      for (int k = 0; k < 6; ++k) P.s[k][i] += half * sdot[k][i];
  }
}

void Solver::Impl::drift(double dt) {
  const std::size_t n = P.size();
  const bool planes = ay.any() || az.any();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    P.x[i] += dt * (P.vx[i] + xs_x[i]);
    P.y[i] += dt * (P.vy[i] + xs_y[i]);
    P.z[i] += dt * (P.vz[i] + xs_z[i]);
    if (planes) {
      keep_inside(ay, P.y[i], P.vy[i]);
      keep_inside(az, P.z[i], P.vz[i]);
    }
  }
}

void Solver::Impl::fail_particle(std::size_t i, const char* what, double v) const {
  std::ostringstream os;
  os << "step " << nsteps + 1 << ", particle " << i << " ("
     << (P.material[i] == 0 ? "projectile" : "target") << ", x=" << fmt_g(P.x[i])
     << " y=" << fmt_g(P.y[i]) << " z=" << fmt_g(P.z[i]) << " m), " << what << ": " << fmt_g(v);
  throw NumericalError(os.str());
}

void Solver::Impl::check_state() const {
  const std::size_t n = P.size();
  std::size_t bad = n;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(min : bad)
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(sum_of_state(i)) || !(P.rho[i] > 0.0) || !std::isfinite(P.rho[i]))
      bad = std::min(bad, i);
  }
  if (bad == n) return;
  // Every quantity finite but their sum overflowed: name the sum.
  const auto q = detail::bad_quantity(P, bad);
  if (q) fail_particle(bad, q->name, q->value);
  fail_particle(bad, "sum of position, velocity, energy, pressure and stress", sum_of_state(bad));
}

// ============================================================================

Solver::Solver(const Scene& scene, const SolverOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {}
Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

double Solver::stable_dt() const {
  return impl_->dt_stable;
}
double Solver::time() const {
  return impl_->t;
}
std::size_t Solver::steps() const {
  return impl_->nsteps;
}
std::size_t Solver::size() const {
  return impl_->P.size();
}
const Particles& Solver::particles() const {
  return impl_->P;
}
double Solver::spacing() const {
  return impl_->dx;
}
double Solver::smoothing_length() const {
  return impl_->h;
}
double Solver::front_face_x() const {
  return impl_->front_x;
}
double Solver::back_face_x() const {
  return impl_->back_x;
}

void Solver::advance(double dt) {
  Impl& s = *impl_;
  if (!(dt > 0) || !std::isfinite(dt))
    throw NumericalError("step " + std::to_string(s.nsteps + 1) + ": time step " + fmt_g(dt) +
                         " is not positive");
  const double half = 0.5 * dt;
  std::visit(
      [&](const auto& m) {
        using Str = typename std::decay_t<decltype(m)>::strength_type;
        s.half_kick(half, has_strength_v<Str>);
        s.drift(dt);
        s.evaluate(m, half);
        s.finish(m, half);
      },
      s.models);
  if (s.driven_active) {
    double w = 0.0;
    for (std::size_t i : s.driven)
      w -= dt * s.P.mass[i] * (s.ax[i] * s.P.vx[i] + s.ay_[i] * s.P.vy[i] + s.az_[i] * s.P.vz[i]);
    s.boundary_work += w;
  }
  s.check_state();
  s.t += dt;
  ++s.nsteps;
}

EnergyBudget Solver::energy() const {
  const Particles& P = impl_->P;
  EnergyBudget b;
  for (std::size_t i = 0; i < P.size(); ++i) {
    b.kinetic_j += 0.5 * P.mass[i] * (P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i] + P.vz[i] * P.vz[i]);
    b.internal_j += P.mass[i] * P.e[i];
  }
  b.boundary_work_j = impl_->boundary_work;
  return b;
}

PointSample Solver::sample(double x, double y, double z) const {
  const Impl& s = *impl_;
  PointSample out;
  const Particles& P = s.P;
  const std::size_t n = P.size();
  const double reach = 2.0 * s.h;
  const models::CubicSpline3D kern{s.h};
  const double ex = (x - s.bx) / s.cs, ey = (y - s.by) / s.cs, ez = (z - s.bz) / s.cs;
  const double NX = static_cast<double>(s.ncx), NY = static_cast<double>(s.ncy),
               NZ = static_cast<double>(s.ncz);
  if (ex < -2 || ey < -2 || ez < -2 || ex > NX + 2 || ey > NY + 2 || ez > NZ + 2) return out;
  const auto cx = static_cast<std::int64_t>(std::floor(ex));
  const auto cy = static_cast<std::int64_t>(std::floor(ey));
  const auto cz = static_cast<std::int64_t>(std::floor(ez));
  double wsum = 0, vsum = 0, f[12] = {}, um[3] = {}, Mx[9] = {}, Au[9] = {};
  struct Nb {
    std::size_t i;
    double sy, oy, sz, oz, vol, w, g[3];
    double xj, yj, zj;
  };
  std::vector<Nb> nbs;
  const detail::CellGrid cells = s.grid();
  for (std::int64_t dz = -2; dz <= 2; ++dz)
    for (std::int64_t dy = -2; dy <= 2; ++dy) {
      const std::int64_t yy = cy + dy, zz = cz + dz;
      if (yy < 0 || zz < 0 || yy >= static_cast<std::int64_t>(s.ncy) ||
          zz >= static_cast<std::int64_t>(s.ncz))
        continue;
      const std::int64_t x0 = std::max<std::int64_t>(cx - 2, 0),
                         x1 = std::min<std::int64_t>(cx + 2, static_cast<std::int64_t>(s.ncx) - 1);
      if (x0 > x1) continue;
      const auto r = cells.row(x0, x1, yy, zz);
      for (std::size_t k = r.first; k < r.second; ++k) {
        const double ddx = x - s.sx[k], ddy = y - s.sy[k], ddz = z - s.sz[k];
        const double r2 = ddx * ddx + ddy * ddy + ddz * ddz;
        if (r2 >= reach * reach) continue;
        const std::size_t sl = s.order[k];
        Nb nb;
        nb.i = sl < n ? sl : s.g_src[sl - n];
        nb.sy = sl < n ? 1.0 : s.g_sy[sl - n];
        nb.oy = sl < n ? 0.0 : s.g_oy[sl - n];
        nb.sz = sl < n ? 1.0 : s.g_sz[sl - n];
        nb.oz = sl < n ? 0.0 : s.g_oz[sl - n];
        // Current positions (the sorted copy is from the last rate evaluation,
        // i.e. the current positions too).
        nb.xj = s.sx[k], nb.yj = s.sy[k], nb.zj = s.sz[k];
        nb.vol = P.mass[nb.i] / P.rho[nb.i];
        nb.w = kern.w(std::sqrt(r2));
        kern.grad(ddx, ddy, ddz, nb.g);
        nbs.push_back(nb);
      }
    }
  for (const Nb& nb : nbs) {
    const std::size_t i = nb.i;
    const double vw = nb.vol * nb.w;
    wsum += vw;
    vsum += vw;
    const double fy = nb.sy, fz = nb.sz;
    const double vals[12] = {P.p[i],
                             P.rho[i],
                             P.vx[i],
                             fy * P.vy[i],
                             fz * P.vz[i],
                             P.s[XX][i] - P.p[i],
                             P.s[YY][i] - P.p[i],
                             P.s[ZZ][i] - P.p[i],
                             fy * P.s[XY][i],
                             fz * P.s[XZ][i],
                             fy * fz * P.s[YZ][i],
                             0.0};
    for (int k = 0; k < 11; ++k) f[k] += vw * vals[k];
  }
  if (vsum < 0.3) return out;
  for (int k = 0; k < 11; ++k) f[k] /= wsum;
  // Displacement field u = x - x0 of each neighbour (images map x0 like x).
  auto disp = [&](const Nb& nb, double u[3]) {
    const std::size_t i = nb.i;
    u[0] = nb.xj - P.x0[i];
    u[1] = nb.yj - (nb.sy * P.y0[i] + nb.oy);
    u[2] = nb.zj - (nb.sz * P.z0[i] + nb.oz);
  };
  for (const Nb& nb : nbs) {
    double u[3];
    disp(nb, u);
    for (int a = 0; a < 3; ++a) um[a] += nb.vol * nb.w * u[a] / wsum;
  }
  // grad u M = sum V_j (u_j - u) (x) grad W, M = sum V_j (x_j - x) (x) grad W,
  // with grad W taken with respect to the sample point.
  for (const Nb& nb : nbs) {
    double u[3];
    disp(nb, u);
    const double d[3] = {nb.xj - x, nb.yj - y, nb.zj - z};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        Mx[3 * a + b] += nb.vol * d[a] * nb.g[b];
        Au[3 * a + b] += nb.vol * (u[a] - um[a]) * nb.g[b];
      }
  }
  Eigen::Matrix3d M = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(Mx);
  Eigen::Matrix3d Am = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(Au);
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  if (std::abs(M.determinant()) > 1e-6) G = Am * M.inverse();
  out.valid = true;
  out.p = f[0];
  out.rho = f[1];
  out.vx = f[2];
  out.vy = f[3];
  out.vz = f[4];
  for (int k = 0; k < 6; ++k) out.stress[static_cast<std::size_t>(k)] = f[5 + k];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      out.displacement_gradient[static_cast<std::size_t>(3 * a + b)] = G(a, b);
  return out;
}

std::vector<std::string> Solver::effects() const {
  const Scene& sc = impl_->scene;
  std::vector<std::string> e{"sph"};
  e.push_back(sc.physics.eos == EosKind::shock ? "shock_eos" : "linear_eos");
  if (sc.physics.strength == StrengthKind::steinberg_guinan) {
    e.push_back("steinberg_guinan");
    if (sc.physics.thermal) e.push_back("thermal_softening");
  } else if (sc.physics.strength == StrengthKind::elastic_plastic) {
    e.push_back("elastic_plastic");
  }
  if (sc.physics.failure == FailureKind::principal_stress) e.push_back("principal_stress_failure");
  if (impl_->alpha > 0 || impl_->beta > 0) e.push_back("artificial_viscosity");
  if (impl_->eps_as > 0) e.push_back("artificial_stress");
  if (impl_->xsph) e.push_back("xsph");
  if (impl_->kernel_correction) e.push_back("kernel_correction");
  if (sc.physics.symmetry_y) e.push_back("symmetry_y");
  if (sc.physics.symmetry_z) e.push_back("symmetry_z");
  if (sc.physics.lateral_periodic) e.push_back("lateral_periodic");
  return e;
}

std::span<const std::size_t> Solver::driven_particles() const {
  return impl_->driven;
}

void Solver::set_driven_state(std::span<const double> pos, std::span<const double> vel) {
  Impl& s = *impl_;
  const std::size_t nd = s.driven.size();
  if (pos.size() != 3 * nd || vel.size() != 3 * nd)
    throw std::invalid_argument("set_driven_state: expected 3 values per driven particle");
  double w = 0.0;
  for (std::size_t k = 0; k < nd; ++k) {
    const std::size_t i = s.driven[k];
    const double v0 = s.P.vx[i] * s.P.vx[i] + s.P.vy[i] * s.P.vy[i] + s.P.vz[i] * s.P.vz[i];
    s.P.x[i] = pos[3 * k], s.P.y[i] = pos[3 * k + 1], s.P.z[i] = pos[3 * k + 2];
    s.P.vx[i] = vel[3 * k], s.P.vy[i] = vel[3 * k + 1], s.P.vz[i] = vel[3 * k + 2];
    const double v1 = s.P.vx[i] * s.P.vx[i] + s.P.vy[i] * s.P.vy[i] + s.P.vz[i] * s.P.vz[i];
    w += 0.5 * s.P.mass[i] * (v1 - v0);
  }
  s.boundary_work += w;
  s.driven_active = nd > 0;
}

std::vector<double> Solver::driven_forces() const {
  const Impl& s = *impl_;
  std::vector<double> f;
  f.reserve(3 * s.driven.size());
  for (std::size_t i : s.driven) {
    f.push_back(s.P.mass[i] * s.ax[i]);
    f.push_back(s.P.mass[i] * s.ay_[i]);
    f.push_back(s.P.mass[i] * s.az_[i]);
  }
  return f;
}

}  // namespace hvi::sim::sph
