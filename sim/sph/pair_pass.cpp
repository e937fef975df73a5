// The pair pass (pair_pass.hpp): packing, the gather over the cells, the term dispatch.
#include "sim/sph/pair_pass.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <limits>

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
  const std::size_t first = first_slot_, last = last_slot_;
  const bool own_work = terms_.failed_own_work;
#pragma omp parallel for num_threads(terms_.threads) schedule(static)
  for (std::size_t k = first; k < last; ++k) {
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

void PairPass::own(const CellList& C, std::uint64_t key0, std::uint64_t key1, std::size_t n) {
  const CellGrid g = C.grid();
  pending_ = false, restricted_ = false, owns_ = true;
  first_cell_ = static_cast<std::size_t>(std::lower_bound(g.cell_key, g.cell_key + g.ncells, key0) -
                                         g.cell_key);
  last_cell_ = static_cast<std::size_t>(std::lower_bound(g.cell_key, g.cell_key + g.ncells, key1) -
                                        g.cell_key);
  first_slot_ = 0, last_slot_ = C.slots();
  const auto& order = C.order();
  computed_.clear();
  for (std::size_t k = g.cell_start[first_cell_]; k < g.cell_start[last_cell_]; ++k)
    if (order[k] < n) computed_.push_back(order[k]);
}

void PairPass::split(const CellList& C, const Ghosts& G, std::size_t n) {
  const std::size_t nc = C.occupied_cells(), ns = C.slots();
  pending_ = false, owns_ = false;
  restricted_ = false;
  first_cell_ = 0, last_cell_ = nc, first_slot_ = 0, last_slot_ = ns;
  if (terms_.comm.serial()) return;
  split_at_ = std::chrono::steady_clock::now();
  // A cell's gather costs about its particles times their neighbours. The particles weigh it
  // (ghost slots cost nothing); balance() learns the rest from the ranks' timings. (Weighing by
  // the stencil's slots as well cost 25 row searches a cell, too slow once debris spreads the
  // grid thin.)
  const CellGrid g = C.grid();
  const auto& order = C.order();
  std::vector<double> weight(nc, 0.0);
  for (std::size_t c = 0; c < nc; ++c)
    for (std::size_t k = g.cell_start[c]; k < g.cell_start[c + 1]; ++k)
      if (order[k] < n) weight[c] += 1.0;
  balance(g, weight);
  const auto r = static_cast<std::size_t>(terms_.comm.rank());
  first_cell_ = cell_bounds_[r], last_cell_ = cell_bounds_[r + 1];
  computed_.clear();
  for (std::size_t k = g.cell_start[first_cell_]; k < g.cell_start[last_cell_]; ++k)
    if (order[k] < n) computed_.push_back(order[k]);
  // The corrected pass's moments read every slot; so does a caller that predicts all.
  if (terms_.kernel_correction || terms_.predict_all) return;
  restricted_ = true;
  reads_.assign(n, 0);
  if (first_cell_ == last_cell_) {
    first_slot_ = last_slot_ = 0;
    return;
  }
  // The stencil of the cell of key K (pair_kernel.hpp's stencil_rows) lies within K -+ reach.
  const auto reach = static_cast<std::uint64_t>(2 * g.ncx * g.ncy + 2 * g.ncx + 2);
  const std::uint64_t k0 = g.cell_key[first_cell_], k1 = g.cell_key[last_cell_ - 1];
  const std::uint64_t lo = k0 > reach ? k0 - reach : 0, hi = k1 + reach;
  const auto* b = std::lower_bound(g.cell_key, g.cell_key + nc, lo);
  const auto* e = std::upper_bound(b, g.cell_key + nc, hi);
  first_slot_ = g.cell_start[b - g.cell_key], last_slot_ = g.cell_start[e - g.cell_key];
  for (std::size_t k = first_slot_; k < last_slot_; ++k) {
    const std::size_t s = order[k];
    reads_[s < n ? s : G.source[s - n]] = 1;
  }
}

// The weights alone balance the gathers only as far as they predict their cost, and a rank's
// share of the rate evaluation is more than its gather (its predict and pack reach 2 cell layers
// past its cells). So once every rank has timed a step, a cell's cost is its weight times the
// gather time per weight of the rank whose range held its key, and each rank's share of the
// total is set so that its gather and the rest of its evaluation (split() to the exchange, less
// the gather) end together. Work outside the evaluation (the FE, rank 0's outputs) is not
// timed: the other collectives would time the waits for it too. Timings are halved into the
// last ones' (noise) and travel with the rates, so every rank computes the same split. The
// split does not change any rate, only which rank computes it.
void PairPass::balance(const CellGrid& g, const std::vector<double>& weight) {
  const std::size_t nc = weight.size();
  const auto ranks = static_cast<std::size_t>(terms_.comm.size());
  std::vector<double> cost = weight, shares(ranks, 1.0 / static_cast<double>(ranks));
  if (balanced_) {
    double all_gather = 0.0, all_weight = 0.0;
    for (std::size_t r = 0; r < ranks; ++r) all_gather += gather_s_[r], all_weight += weight_of_[r];
    const double mean = all_weight > 0.0 ? all_gather / all_weight : 0.0;
    std::vector<double> density(ranks, mean);
    for (std::size_t r = 0; r < ranks; ++r)
      if (weight_of_[r] > 0.0 && gather_s_[r] > 0.0) density[r] = gather_s_[r] / weight_of_[r];
    double total = 0.0;
    for (std::size_t c = 0; c < nc; ++c) {
      const auto at = std::upper_bound(first_key_.begin(), first_key_.end(), g.cell_key[c]);
      const auto r =
          at == first_key_.begin() ? 0 : static_cast<std::size_t>(at - first_key_.begin() - 1);
      cost[c] = weight[c] * density[r];
      total += cost[c];
    }
    std::vector<double> rest(ranks);  // each rank's evaluation less its gather
    double all_rest = 0.0;
    for (std::size_t r = 0; r < ranks; ++r)
      all_rest += rest[r] = std::max(busy_s_[r] - gather_s_[r], 0.0);
    const double end = (all_rest + total) / static_cast<double>(ranks);
    double sum = 0.0;
    for (std::size_t r = 0; r < ranks; ++r) sum += shares[r] = std::max(end - rest[r], 0.0);
    if (sum > 0.0 && total > 0.0)
      for (auto& x : shares) x /= sum;
    else
      cost = weight, std::fill(shares.begin(), shares.end(), 1.0 / static_cast<double>(ranks));
  }
  cell_bounds_ = par::split_by_shares(cost, shares);
  first_key_.assign(ranks, std::numeric_limits<std::uint64_t>::max());
  weight_of_.assign(ranks, 0.0);
  for (std::size_t r = 0; r < ranks; ++r) {
    if (cell_bounds_[r] < nc) first_key_[r] = g.cell_key[cell_bounds_[r]];
    for (std::size_t c = cell_bounds_[r]; c < cell_bounds_[r + 1]; ++c) weight_of_[r] += weight[c];
  }
}

void PairPass::exchange(const CellList& C, std::size_t n, bool strength, Rates& R) {
  if (!pending_) return;
  exchange_rates(C, n, strength, strength, R);
  pending_ = false;
}

void PairPass::exchange_rates(const CellList& C, std::size_t n, bool strength, bool with_sdot,
                              Rates& R) {
  if (terms_.comm.serial()) return;
  const double busy =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - split_at_).count();
  const bool xsph = terms_.xsph;
  const CellGrid g = C.grid();
  const auto& order = C.order();
  std::vector<double*> one{R.drho.data(), R.ax.data(), R.ay.data(),
                           R.az.data(),   R.de.data(), R.signal.data()};
  if (xsph)
    for (double* f : {R.xsph_x.data(), R.xsph_y.data(), R.xsph_z.data()}) one.push_back(f);
  if (with_sdot)
    for (auto& c : R.sdot) one.push_back(c.data());
  const std::size_t width = one.size() + (strength ? 9 : 0);
  // The particles of rank r's cells, in slot order: the layout of its share of the exchange.
  auto for_each_particle = [&](std::size_t r, auto&& f) {
    for (std::size_t k = g.cell_start[cell_bounds_[r]]; k < g.cell_start[cell_bounds_[r + 1]]; ++k)
      if (order[k] < n) f(static_cast<std::size_t>(order[k]));
  };
  const auto ranks = static_cast<std::size_t>(terms_.comm.size());
  std::vector<std::size_t> counts(ranks, 0);
  for (std::size_t r = 0; r < ranks; ++r) for_each_particle(r, [&](std::size_t) { ++counts[r]; });
  // Each rank's block ends with its two timings (balance()).
  for (auto& c : counts) c = c * width + 2;
  const auto me = static_cast<std::size_t>(terms_.comm.rank());
  mine_.resize(counts[me]);
  std::size_t q = 0;
  for_each_particle(me, [&](std::size_t i) {
    for (double* f : one) mine_[q++] = f[i];
    if (strength)
      for (int c = 0; c < 9; ++c) mine_[q++] = R.L[9 * i + static_cast<std::size_t>(c)];
  });
  mine_[q++] = busy, mine_[q++] = gather_time_s_;
  std::size_t total = 0;
  for (auto c : counts) total += c;
  all_.resize(total);
  terms_.comm.allgatherv(mine_, counts, all_);
  q = 0;
  bool every_rank_timed = true;
  busy_s_.resize(ranks), gather_s_.resize(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    if (r == me) {
      q += counts[r] - 2;
    } else {
      for_each_particle(r, [&](std::size_t i) {
        for (double* f : one) f[i] = all_[q++];
        if (strength)
          for (int c = 0; c < 9; ++c) R.L[9 * i + static_cast<std::size_t>(c)] = all_[q++];
      });
    }
    const double b = all_[q++], gt = all_[q++];
    every_rank_timed = every_rank_timed && b > 0.0;
    busy_s_[r] = balanced_ ? 0.5 * (busy_s_[r] + b) : b;
    gather_s_[r] = balanced_ ? 0.5 * (gather_s_[r] + gt) : gt;
  }
  balanced_ = every_rank_timed;
}

template <bool Str, bool AS, bool XS, bool KC, bool GS>
void PairPass::gather(const CellList& C, std::size_t n, Rates& R) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t first = first_cell_, last = last_cell_;
  const detail::PassContext ctx = context(C, n, R);
  const bool simd = detail::have_avx2();
#pragma omp parallel num_threads(terms_.threads)
  {
    auto& nb = scratch_[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 32)
    for (std::size_t c = first; c < last; ++c) {
      if (simd)
        detail::gather_cell_avx2<Str, AS, XS, KC, GS>(ctx, c, nb);
      else
        detail::gather_cell_base<Str, AS, XS, KC, GS>(ctx, c, nb);
    }
  }
  gather_time_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
      exchange_rates(C, n, true, false, R);
      rows_cached_ = false;
      apply_correction(Q, R, n);
      return;
    }
  }
  gather_pressure<Str, AS, XS, false>(C, n, R);
  pending_ = !terms_.comm.serial() && !terms_.halo;
}

}  // namespace hvi::sim::sph
