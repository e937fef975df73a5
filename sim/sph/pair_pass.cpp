// The pair pass (pair_pass.hpp): packing, the gather over the cells, the term dispatch.
#include "sim/sph/pair_pass.hpp"

#include <omp.h>

#include <algorithm>

#include "sim/models/kernel.hpp"
#include "sim/sph/pair_kernel.hpp"

namespace hvi::sim::sph {

std::string simd_clone() {
  if (!detail::have_avx2()) return "baseline";
  return detail::have_avx512() ? "avx512" : "avx2";
}

PairPass::PairPass(const PairTerms& terms)
    : terms_(terms),
      inv_w_dx_(1.0 / models::CubicSpline3D{terms.h}.w(terms.spacing)),
      scratch_(static_cast<std::size_t>(terms.threads)) {}
PairPass::~PairPass() = default;
PairPass::PairPass(PairPass&&) noexcept = default;
PairPass& PairPass::operator=(PairPass&&) noexcept = default;

void PairPass::run(bool strength, const Particles& P, const PredictedState& Q, const Ghosts& G,
                   const CellList& C, const Driven& D, Rates& R) {
  const bool as = terms_.artificial_stress, xs = terms_.xsph;
  auto with_terms = [&]<bool Str>() {
    pack<Str>(P, Q, G, C);
    if (as && xs)
      rates<Str, true, true>(P, Q, G, C, D, R);
    else if (as)
      rates<Str, true, false>(P, Q, G, C, D, R);
    else if (xs)
      rates<Str, false, true>(P, Q, G, C, D, R);
    else
      rates<Str, false, false>(P, Q, G, C, D, R);
  };
  if (strength)
    with_terms.template operator()<true>();
  else
    with_terms.template operator()<false>();
}

template <bool Str>
void PairPass::pack(const Particles& P, const PredictedState& Q, const Ghosts& G,
                    const CellList& C) {
  const std::size_t n = P.size(), ns = C.slots();
  const auto& order = C.order();
  for (auto* v : {&vx_, &vy_, &vz_, &m_, &rho_, &c_, &vol_, &vs_}) v->resize(ns);
  for (int c = 0; c < (Str ? 6 : 1); ++c) a_[c].resize(ns), r_[c].resize(ns);
  const bool riemann = terms_.riemann;
  if (riemann) slope_.resize(ns), impedance_.resize(ns);
  const bool own_work = terms_.failed_own_work;
#pragma omp parallel for num_threads(terms_.threads) schedule(static)
  for (std::size_t k = 0; k < ns; ++k) {
    const std::size_t s = order[k];
    const std::size_t i = s < n ? s : G.source[s - n];
    double fy = 1.0, fz = 1.0;
    if (s >= n) fy = G.sign_y[s - n], fz = G.sign_z[s - n];
    vx_[k] = Q.vx[i];
    vy_[k] = fy * Q.vy[i];
    vz_[k] = fz * Q.vz[i];
    m_[k] = P.mass[i];
    const double rho = Q.rho[i];
    rho_[k] = rho;
    c_[k] = Q.c[i];
    vol_[k] = P.mass[i] / rho;
    // With physics.failed_own_work the sign carries whether the particle has failed
    // (pair_kernel.hpp: the energy split); without it every scale stays positive.
    vs_[k] = own_work && P.damage[i] >= 1.0 ? -P.viscosity_scale[i] : P.viscosity_scale[i];
    const double ir2 = 1.0 / (rho * rho);
    if (riemann) slope_[k] = terms_.hugoniot_slope[P.material[i]], impedance_[k] = rho * Q.c[i];
    if constexpr (Str) {
      const double f[6] = {1.0, 1.0, 1.0, fy, fz, fy * fz};
      for (int c = 0; c < 6; ++c) {
        a_[c][k] = f[c] * Q.sigma[c][i] * ir2;
        r_[c][k] = f[c] * Q.R[c][i];
      }
    } else {
      a_[0][k] = Q.sigma[0][i] * ir2;
      r_[0][k] = Q.R[0][i];
    }
  }
}

detail::PassContext PairPass::context(const CellList& C, std::size_t n, Rates& R) {
  detail::PassContext ctx{};
  ctx.n = n;
  auto& d = ctx.d;
  d.x = C.x().data(), d.y = C.y().data(), d.z = C.z().data();
  d.vx = vx_.data(), d.vy = vy_.data(), d.vz = vz_.data();
  d.m = m_.data(), d.rho = rho_.data(), d.c = c_.data(), d.vol = vol_.data();
  d.vs = vs_.data();
  for (int c = 0; c < 9; ++c) d.a[c] = a_[c].empty() ? nullptr : a_[c].data();
  for (int c = 0; c < 6; ++c) d.r[c] = r_[c].empty() ? nullptr : r_[c].data();
  d.slope = slope_.empty() ? nullptr : slope_.data();
  d.impedance = impedance_.empty() ? nullptr : impedance_.data();
  d.pressure = pressure_.empty() ? nullptr : pressure_.data();
  for (int c = 0; c < 6; ++c)
    d.inverse_moments[c] = slot_inverse_[c].empty() ? nullptr : slot_inverse_[c].data();
  d.ghost = C.ghost().data();
  d.order = C.order().data();
  auto& g = ctx.g;
  g = C.grid();
  if (terms_.kernel_correction) {
    g.row_cache = row_cache_.data();
    g.row_count = row_count_.data();
    g.rows_valid = rows_cached_;
  }
  auto& k = ctx.k;
  detail::set_kernel_constants(k, terms_.h);
  k.viscosity = terms_.viscosity, k.inv_w_dx = inv_w_dx_;
  auto& o = ctx.out;
  o.drho = R.drho.data(), o.ax = R.ax.data(), o.ay = R.ay.data(), o.az = R.az.data();
  o.de = R.de.data(), o.L = R.L.data();
  o.xs_x = R.xsph_x.data(), o.xs_y = R.xsph_y.data(), o.xs_z = R.xsph_z.data();
  o.signal = R.signal.data(), o.eps_xsph = terms_.xsph_epsilon;
  return ctx;
}

void PairPass::cover_all(const CellList& C) {
  covered_.assign(1, {0, C.occupied_cells()});
}

void PairPass::cover(const CellList& C, std::uint64_t y0, std::uint64_t y1, std::uint64_t z0,
                     std::uint64_t z1) {
  const CellGrid g = C.grid();
  const auto ny = static_cast<std::uint64_t>(g.ncy), nx = static_cast<std::uint64_t>(g.ncx);
  auto first_at_or_after = [&](std::uint64_t key) {
    return static_cast<std::size_t>(std::lower_bound(g.cell_key, g.cell_key + g.ncells, key) -
                                    g.cell_key);
  };
  covered_.clear();
  for (std::uint64_t cz = z0; cz < z1 && y0 < y1; ++cz) {
    const std::size_t a = first_at_or_after((cz * ny + y0) * nx);
    const std::size_t b = first_at_or_after((cz * ny + y1) * nx);
    if (a == b) continue;
    if (!covered_.empty() && covered_.back().second == a)
      covered_.back().second = b;  // a whole-width tile: the columns join
    else
      covered_.emplace_back(a, b);
  }
  // Several ranges are flattened for the gather's one parallel loop.
  covered_cells_.clear();
  if (covered_.size() > 1)
    for (const auto& [a, b] : covered_)
      for (std::size_t c = a; c < b; ++c) covered_cells_.push_back(static_cast<std::uint32_t>(c));
}

template <bool Str, bool AS, bool XS, bool KC, bool GS>
void PairPass::gather(const CellList& C, std::size_t n, Rates& R) {
  const detail::PassContext ctx = context(C, n, R);
  const bool simd = detail::have_avx2();
  // One range (one rank, or a tile as wide as the frame) is looped over directly; several
  // through their flattened list (cover).
  const bool one_range = covered_.size() == 1;
  const std::size_t first = one_range ? covered_[0].first : 0;
  const std::size_t last = one_range ? covered_[0].second : covered_cells_.size();
  const std::uint32_t* cells = covered_cells_.data();
#pragma omp parallel num_threads(terms_.threads)
  {
    auto& nb = scratch_[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 32)
    for (std::size_t k = first; k < last; ++k) {
      const std::size_t c = one_range ? k : cells[k];
      if (simd)
        detail::gather_cell_avx2<Str, AS, XS, KC, GS>(ctx, c, nb);
      else
        detail::gather_cell_base<Str, AS, XS, KC, GS>(ctx, c, nb);
    }
  }
}

// The gather with the pair pressure the scene names: the Riemann solver's or the particles'.
template <bool Str, bool AS, bool XS, bool KC>
void PairPass::gather_pressure(const CellList& C, std::size_t n, Rates& R) {
  if (terms_.riemann)
    gather<Str, AS, XS, KC, true>(C, n, R);
  else
    gather<Str, AS, XS, KC, false>(C, n, R);
}

// The pass the scene names: corrected (strength models only) or plain.
template <bool Str, bool AS, bool XS>
void PairPass::rates(const Particles& P, const PredictedState& Q, const Ghosts& G,
                     const CellList& C, const Driven& D, Rates& R) {
  const std::size_t n = P.size();
  if constexpr (Str) {
    if (terms_.kernel_correction) {
      correct_kernel(Q, G, C, D, R, n);
      gather_pressure<true, AS, XS, true>(C, n, R);
      rows_cached_ = false;
      apply_correction(Q, R, n);
      return;
    }
  }
  gather_pressure<Str, AS, XS, false>(C, n, R);
}

}  // namespace hvi::sim::sph
