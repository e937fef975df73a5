// Eigen-analyses of the brick: its highest frequency (the stable time step) and
// the Bloch modes of a discretised plate strip (dispersion of the FE far field).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>

#include "core/error.hpp"
#include "sim/fe/bloch.hpp"
#include "sim/fe/element.hpp"

namespace hvi::sim::fe {

namespace detail {

double omega_max_squared(const std::vector<double>& k24, double corner_mass) {
  const Eigen::Map<const Eigen::Matrix<double, 24, 24, Eigen::RowMajor>> K(k24.data());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 24, 24>> es(K / corner_mass,
                                                                  Eigen::EigenvaluesOnly);
  return es.eigenvalues().maxCoeff();
}

}  // namespace detail

std::vector<BlochMode> bloch_modes(const Material& material, double thickness_m, int layers,
                                   double hz, double k_rad_m, const Options& options) {
  if (layers < 1 || thickness_m <= 0.0 || hz <= 0.0)
    throw InputError("fe::bloch_modes", "need layers >= 1, thickness > 0 and hz > 0");
  const double mu = material.shear_modulus_pa;
  const double lambda = material.bulk_modulus_pa() - 2.0 * mu / 3.0;
  const double hx = thickness_m / layers, hy = hz;  // hy is irrelevant for u(y) = const
  const auto k24 =
      element_stiffness(hx, hy, hz, lambda, mu, options.integration, options.hourglass_coefficient);
  const Eigen::Map<const Eigen::Matrix<double, 24, 24, Eigen::RowMajor>> Ke(k24.data());
  // Reduced dofs: (node row i, component x or z): 2 (layers + 1).
  const int nd = 2 * (layers + 1);
  using C = std::complex<double>;
  Eigen::MatrixXcd K = Eigen::MatrixXcd::Zero(nd, nd);
  Eigen::VectorXd M = Eigen::VectorXd::Zero(nd);
  const double corner = material.density_kg_m3 * hx * hy * hz / 8.0;
  const C phase = std::polar(1.0, k_rad_m * hz);
  for (int e = 0; e < layers; ++e) {
    Eigen::MatrixXcd T = Eigen::MatrixXcd::Zero(24, nd);
    for (int n = 0; n < 8; ++n) {
      const int a = (n >> 2) & 1, c = n & 1;
      const C ph = c ? phase : C(1.0);
      T(3 * n + 0, 2 * (e + a) + 0) = ph;  // u_x
      T(3 * n + 2, 2 * (e + a) + 1) = ph;  // u_z; u_y = 0
      M(2 * (e + a) + 0) += corner;
      M(2 * (e + a) + 1) += corner;
    }
    K += T.adjoint() * Ke.cast<C>() * T;
  }
  // Each element's 8 corners map onto 2 (x) node rows x 2 components; the mass
  // above counts 8 corners per element like the stiffness does.
  Eigen::MatrixXcd A(nd, nd);
  for (int r = 0; r < nd; ++r)
    for (int c = 0; c < nd; ++c) A(r, c) = K(r, c) / std::sqrt(M(r) * M(c));
  A = 0.5 * (A + A.adjoint()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(A);
  std::vector<BlochMode> out;
  for (int m = 0; m < nd; ++m) {
    BlochMode b;
    b.omega_rad_s = std::sqrt(std::max(0.0, es.eigenvalues()(m)));
    // Parity: symmetric modes have u_z(i) = u_z(L - i), u_x(i) = -u_x(L - i).
    const Eigen::VectorXcd v = es.eigenvectors().col(m);
    double sym = 0.0, anti = 0.0;
    for (int i = 0; i <= layers; ++i) {
      const int j = layers - i;
      sym += std::norm(v(2 * i + 1) - v(2 * j + 1)) + std::norm(v(2 * i) + v(2 * j));
      anti += std::norm(v(2 * i + 1) + v(2 * j + 1)) + std::norm(v(2 * i) - v(2 * j));
    }
    b.symmetric = sym < anti;
    out.push_back(b);
  }
  return out;
}

}  // namespace hvi::sim::fe
