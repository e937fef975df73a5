// Brick stiffness by integration rule and its Walsh blocks (the eigen-analyses
// are in element_modes.cpp, which keeps each translation unit quick to compile).
#include "sim/fe/element.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace hvi::sim::fe {
namespace {

constexpr double sgn(int bit) {
  return bit ? 1.0 : -1.0;
}

// Walsh matrix W[n][w].
double walsh(int n, int w) {
  double v = 1.0;
  for (int axis = 4; axis >= 1; axis >>= 1)
    if (w & axis) v *= sgn((n & axis) != 0);
  return v;
}

// d N_n / d x_m at local point xi (xi in [-1, 1]^3), brick of sizes h.
double dshape(int n, int m, const std::array<double, 3>& xi, const std::array<double, 3>& h) {
  double v = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double s = sgn((n & detail::axis_bit(a)) != 0);
    if (a == m)
      v *= s / h[a];  // d/dx of (1 + s xi)/2 with xi = 2 (x - xc) / h
    else
      v *= 0.5 * (1.0 + s * xi[a]);
  }
  return v;
}

// Energy sum over quadrature points of the 9 x 24 displacement-gradient matrix,
// row (d, m) = du_d/dx_m, with per-row evaluation points.
Eigen::MatrixXd integrate(const std::array<double, 3>& h, double lambda, double mu, bool one_point,
                          bool selective) {
  Eigen::Matrix<double, 6, 6> D = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) D(i, j) = lambda;
    D(i, i) = lambda + 2.0 * mu;
    D(3 + i, 3 + i) = mu;
  }
  const double g = 1.0 / std::sqrt(3.0);
  std::vector<std::array<double, 3>> pts;
  double w = 0.0;
  if (one_point) {
    pts.push_back({0.0, 0.0, 0.0});
    w = h[0] * h[1] * h[2];
  } else {
    for (int q = 0; q < 8; ++q) pts.push_back({q & 4 ? g : -g, q & 2 ? g : -g, q & 1 ? g : -g});
    w = h[0] * h[1] * h[2] / 8.0;
  }
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(24, 24);
  for (const auto& p : pts) {
    Eigen::Matrix<double, 9, 24> G = Eigen::Matrix<double, 9, 24>::Zero();
    for (int d = 0; d < 3; ++d)
      for (int m = 0; m < 3; ++m) {
        std::array<double, 3> xi = p;
        if (selective && m != d) xi[d] = 0.0;  // shear gradient at the mid-plane along x_d
        for (int n = 0; n < 8; ++n) G(3 * d + m, 3 * n + d) = dshape(n, m, xi, h);
      }
    Eigen::Matrix<double, 6, 24> B;
    B.row(0) = G.row(0);
    B.row(1) = G.row(4);
    B.row(2) = G.row(8);
    B.row(3) = G.row(1) + G.row(3);  // gamma_xy
    B.row(4) = G.row(5) + G.row(7);  // gamma_yz
    B.row(5) = G.row(2) + G.row(6);  // gamma_xz
    K += w * B.transpose() * D * B;
  }
  return K;
}

// Wilson-Taylor incompatible modes: u += sum_a (1 - xi_a^2) alpha_a per component,
// condensed out. Exact in pure bending of a rectangular brick (no shear and no
// Poisson stiffening), constant-strain patch test exact on rectangles.
Eigen::MatrixXd incompatible(const std::array<double, 3>& h, double lambda, double mu) {
  Eigen::Matrix<double, 6, 6> D = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) D(i, j) = lambda;
    D(i, i) = lambda + 2.0 * mu;
    D(3 + i, 3 + i) = mu;
  }
  const double g = 1.0 / std::sqrt(3.0), w = h[0] * h[1] * h[2] / 8.0;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(33, 33);
  for (int q = 0; q < 8; ++q) {
    const std::array<double, 3> p{q & 4 ? g : -g, q & 2 ? g : -g, q & 1 ? g : -g};
    Eigen::Matrix<double, 9, 33> G = Eigen::Matrix<double, 9, 33>::Zero();
    for (int d = 0; d < 3; ++d)
      for (int m = 0; m < 3; ++m) {
        for (int n = 0; n < 8; ++n) G(3 * d + m, 3 * n + d) = dshape(n, m, p, h);
        // d/dx_m of (1 - xi_m^2) = -2 xi_m * 2 / h_m; the other bubbles do not vary along x_m.
        G(3 * d + m, 24 + 3 * m + d) =
            -4.0 * p[static_cast<std::size_t>(m)] / h[static_cast<std::size_t>(m)];
      }
    Eigen::Matrix<double, 6, 33> B;
    B.row(0) = G.row(0);
    B.row(1) = G.row(4);
    B.row(2) = G.row(8);
    B.row(3) = G.row(1) + G.row(3);
    B.row(4) = G.row(5) + G.row(7);
    B.row(5) = G.row(2) + G.row(6);
    K += w * B.transpose() * D * B;
  }
  const Eigen::MatrixXd Kcc = K.topLeftCorner(24, 24), Kci = K.topRightCorner(24, 9);
  const Eigen::MatrixXd Kii = K.bottomRightCorner(9, 9);
  return Kcc - Kci * Kii.ldlt().solve(Kci.transpose());
}

Eigen::MatrixXd walsh24() {
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(24, 24);
  for (int n = 0; n < 8; ++n)
    for (int w = 0; w < 8; ++w)
      for (int d = 0; d < 3; ++d) W(3 * n + d, 3 * w + d) = walsh(n, w);
  return W;
}

}  // namespace

std::vector<double> element_stiffness(double hx, double hy, double hz, double lambda, double mu,
                                      Integration integration, double hourglass_coefficient) {
  const std::array<double, 3> h{hx, hy, hz};
  Eigen::MatrixXd K;
  switch (integration) {
    case Integration::incompatible_modes:
      K = incompatible(h, lambda, mu);
      break;
    case Integration::selective_shear:
      K = integrate(h, lambda, mu, false, true);
      break;
    case Integration::full:
      K = integrate(h, lambda, mu, false, false);
      break;
    case Integration::one_point: {
      // Centroid stiffness plus a diagonal stiffness on each hourglass mode
      // (Walsh modes with two or three bits), a fraction of the fully
      // integrated element's.
      const Eigen::MatrixXd W = walsh24();
      const Eigen::MatrixXd Kf = integrate(h, lambda, mu, false, false);
      const Eigen::MatrixXd Kfh = W.transpose() * Kf * W;
      Eigen::MatrixXd Kh = W.transpose() * integrate(h, lambda, mu, true, false) * W;
      for (int w = 0; w < 8; ++w) {
        if (w == 0 || w == 1 || w == 2 || w == 4) continue;
        for (int d = 0; d < 3; ++d)
          Kh(3 * w + d, 3 * w + d) += hourglass_coefficient * Kfh(3 * w + d, 3 * w + d);
      }
      K = W * Kh * W.transpose() / 64.0;
      break;
    }
  }
  std::vector<double> out(24 * 24);
  for (int r = 0; r < 24; ++r)
    for (int c = 0; c < 24; ++c)
      out[static_cast<std::size_t>(24 * r + c)] = 0.5 * (K(r, c) + K(c, r));
  return out;
}

namespace detail {

WalshBlocks walsh_blocks(const std::vector<double>& k24) {
  const Eigen::Map<const Eigen::Matrix<double, 24, 24, Eigen::RowMajor>> K(k24.data());
  const Eigen::MatrixXd W = walsh24();
  const Eigen::MatrixXd Kh = W.transpose() * K * W / 64.0;
  WalshBlocks out;
  double scale = Kh.cwiseAbs().maxCoeff(), off = 0.0;
  for (int r = 0; r < 24; ++r)
    for (int c = 0; c < 24; ++c) {
      const int wr = r / 3, dr = r % 3, wc = c / 3, dc = c % 3;
      const int pr = wr ^ axis_bit(dr), pc = wc ^ axis_bit(dc);
      if (pr == pc)
        out.b[static_cast<std::size_t>(pr)][static_cast<std::size_t>(dr)]
             [static_cast<std::size_t>(dc)] = Kh(r, c);
      else
        off = std::max(off, std::abs(Kh(r, c)));
    }
  if (off > 1e-10 * scale)
    throw NumericalError(
        "fe: brick stiffness is not block diagonal in the Walsh basis (off-block " +
        std::to_string(off / scale) + " of the largest entry)");
  return out;
}

}  // namespace detail

}  // namespace hvi::sim::fe
