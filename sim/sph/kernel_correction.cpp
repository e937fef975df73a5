// The kernel-gradient correction of the pair pass (pair_pass.hpp, docs/sph.md): kernel
// moments M_i = sum_j V_j (x_j - x_i) (x) grad W_ij, B_i = M_i^-1, and the slots' stress term
// C = (sigma / rho^2) B, mirrored for ghosts like a tensor; after the pair pass L <- L B and
// drho = -rho tr(L B), so that the density follows the same corrected divergence whose
// pressure work the pair forces do (energy stays conserved through de).
#include <omp.h>

#include <Eigen/Dense>
#include <cmath>

#include "sim/models/tensor.hpp"
#include "sim/sph/pair_kernel.hpp"
#include "sim/sph/pair_pass.hpp"

namespace hvi::sim::sph {

using models::XX, models::YY, models::ZZ, models::XY, models::XZ, models::YZ;

// The eigenvalues of M are floored at kMomentFloor: a particle with few neighbours -- a
// corner, a fragment -- would otherwise amplify its stress without bound; B is then at most
// 1/floor.
void PairPass::correct_kernel(const PredictedState& Q, const Ghosts& G, const CellList& C,
                              const Driven& D, Rates& R, std::size_t n) {
  constexpr double kMomentFloor = 0.6;
  const std::size_t ns = C.slots(), nc = C.occupied_cells();
  moments_.assign(6 * n, 0.0);
  inverse_.resize(6 * n);
  row_cache_.resize(25 * nc);
  row_count_.resize(nc);
  rows_cached_ = false;
  {
    const detail::PassContext ctx = context(C, n, R);
    const bool simd = detail::have_avx2();
    double* out = moments_.data();
#pragma omp parallel num_threads(terms_.threads)
    {
      auto& nb = scratch_[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 32)
      for (std::size_t c = 0; c < nc; ++c) {
        if (simd)
          detail::moments_cell_avx2(ctx, c, nb, out);
        else
          detail::moments_cell_base(ctx, c, nb, out);
      }
    }
  }
  rows_cached_ = true;
  const auto& order = C.order();
  // The particles of the cell list (on one rank all of them; with distributed particles this
  // rank's own and halo ones), in slot order: each B depends on its particle alone.
#pragma omp parallel for num_threads(terms_.threads) schedule(static)
  for (std::size_t k = 0; k < ns; ++k) {
    if (order[k] >= n) continue;
    const std::size_t i = order[k];
    double* b = &inverse_[6 * i];
    // A driven particle's kernel is cut by the tie, not by a free face: the FE
    // beyond carries the stiffness its missing neighbours would.
    if (D.moves(i)) {
      b[0] = b[1] = b[2] = 1.0, b[3] = b[4] = b[5] = 0.0;
      continue;
    }
    const double* m = &moments_[6 * i];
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
  for (int c = 0; c < 9; ++c) a_[c].resize(ns);
  // With the Riemann solver the pair's pressure is p* and C takes the deviator alone; the
  // slots carry p and B for it (pair_kernel.hpp).
  const bool riemann = terms_.riemann;
  if (riemann) {
    pressure_.resize(ns);
    for (auto& v : slot_inverse_) v.resize(ns);
  }
#pragma omp parallel for num_threads(terms_.threads) schedule(static)
  for (std::size_t k = 0; k < ns; ++k) {
    const std::size_t s = order[k];
    const std::size_t i = s < n ? s : G.source[s - n];
    const double f[3] = {1.0, s >= n ? G.sign_y[s - n] : 1.0, s >= n ? G.sign_z[s - n] : 1.0};
    const double ir2 = 1.0 / (Q.rho[i] * Q.rho[i]);
    double A[9] = {Q.sigma[XX][i], Q.sigma[XY][i], Q.sigma[XZ][i], Q.sigma[XY][i], Q.sigma[YY][i],
                   Q.sigma[YZ][i], Q.sigma[XZ][i], Q.sigma[YZ][i], Q.sigma[ZZ][i]};
    const double* b = &inverse_[6 * i];
    if (riemann) {
      const double p = -(A[0] + A[4] + A[8]) / 3.0;
      A[0] += p, A[4] += p, A[8] += p;
      pressure_[k] = p;
      const double fb[6] = {1.0, 1.0, 1.0, f[1], f[2], f[1] * f[2]};
      for (int c = 0; c < 6; ++c) slot_inverse_[c][k] = fb[c] * b[c];
    }
    const double B[9] = {b[0], b[3], b[4], b[3], b[1], b[5], b[4], b[5], b[2]};
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q)
        a_[3 * r + q][k] = f[r] * f[q] * ir2 *
                           (A[3 * r] * B[q] + A[3 * r + 1] * B[3 + q] + A[3 * r + 2] * B[6 + q]);
  }
}

void PairPass::apply_correction(const PredictedState& Q, Rates& R, std::size_t n) {
#pragma omp parallel for num_threads(terms_.threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double* b = &inverse_[6 * i];
    const double B[9] = {b[0], b[3], b[4], b[3], b[1], b[5], b[4], b[5], b[2]};
    double* l = &R.L[9 * i];
    double c[9];
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q)
        c[3 * r + q] = l[3 * r] * B[q] + l[3 * r + 1] * B[3 + q] + l[3 * r + 2] * B[6 + q];
    for (int k = 0; k < 9; ++k) l[k] = c[k];
    R.drho[i] = -Q.rho[i] * (c[0] + c[4] + c[8]);
  }
}

}  // namespace hvi::sim::sph
