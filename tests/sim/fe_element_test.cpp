// The brick element: rigid modes, hourglass modes, patch test, the Walsh-block
// hot loop against the dense stiffness, and bending accuracy (Bloch analysis of
// the discretised plate against Kirchhoff and plate theory at long wavelength).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>

#include "core/material.hpp"
#include "sim/fe/solver.hpp"

namespace {

using hvi::sim::fe::Integration;

struct Lame {
  double lambda, mu, rho;
};
Lame al2024() {
  const auto m = hvi::load_material("al2024");
  return {m.bulk_modulus_pa() - 2.0 * m.shear_modulus_pa / 3.0, m.shear_modulus_pa,
          m.density_kg_m3};
}

int zero_modes(Integration integ, double kappa) {
  const Lame L = al2024();
  const auto k =
      hvi::sim::fe::element_stiffness(0.5e-3, 1e-3, 0.8e-3, L.lambda, L.mu, integ, kappa);
  Eigen::Map<const Eigen::Matrix<double, 24, 24, Eigen::RowMajor>> K(k.data());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 24, 24>> es(K);
  const double top = es.eigenvalues().maxCoeff();
  int zeros = 0;
  for (int i = 0; i < 24; ++i) zeros += std::abs(es.eigenvalues()(i)) < 1e-10 * top;
  EXPECT_GT(es.eigenvalues().minCoeff(), -1e-10 * top);  // positive semi-definite
  return zeros;
}

TEST(FeElement, OnlyRigidBodyModesHaveZeroEnergy) {
  EXPECT_EQ(zero_modes(Integration::incompatible_modes, 0.0), 6);
  EXPECT_EQ(zero_modes(Integration::selective_shear, 0.0), 6);
  EXPECT_EQ(zero_modes(Integration::full, 0.0), 6);
  // One-point integration: 12 hourglass modes (4 patterns x 3 components)...
  EXPECT_EQ(zero_modes(Integration::one_point, 0.0), 18);
  // ... which the hourglass stiffness removes.
  EXPECT_EQ(zero_modes(Integration::one_point, 0.05), 6);
}

// Constant strain: nodal forces are the face tractions sigma.n A / 4 (every rule).
TEST(FeElement, PassesTheConstantStrainPatchTest) {
  const Lame L = al2024();
  const double h[3] = {0.5e-3, 1e-3, 0.8e-3};
  Eigen::Matrix3d eps;
  eps << 1e-3, 2e-4, -3e-4, 2e-4, -5e-4, 4e-4, -3e-4, 4e-4, 7e-4;
  const Eigen::Matrix3d sig =
      L.lambda * eps.trace() * Eigen::Matrix3d::Identity() + 2.0 * L.mu * eps;
  for (auto integ : {Integration::incompatible_modes, Integration::selective_shear,
                     Integration::full, Integration::one_point}) {
    const auto k = hvi::sim::fe::element_stiffness(h[0], h[1], h[2], L.lambda, L.mu, integ, 0.05);
    Eigen::Map<const Eigen::Matrix<double, 24, 24, Eigen::RowMajor>> K(k.data());
    Eigen::Matrix<double, 24, 1> u;
    for (int n = 0; n < 8; ++n) {
      const Eigen::Vector3d x((n & 4 ? 0.5 : -0.5) * h[0], (n & 2 ? 0.5 : -0.5) * h[1],
                              (n & 1 ? 0.5 : -0.5) * h[2]);
      u.segment<3>(3 * n) = eps * x;
    }
    const Eigen::Matrix<double, 24, 1> f = K * u;
    for (int n = 0; n < 8; ++n) {
      Eigen::Vector3d expect = Eigen::Vector3d::Zero();
      const double area[3] = {h[1] * h[2], h[0] * h[2], h[0] * h[1]};
      for (int a = 0; a < 3; ++a) {
        const double s = (n & (a == 0 ? 4 : a == 1 ? 2 : 1)) ? 1.0 : -1.0;
        expect += sig.col(a) * s * area[a] / 4.0;
      }
      for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(f(3 * n + d), expect(d), 1e-9 * sig.norm() * area[0]) << "node " << n;
    }
  }
}

// The structured hot loop (Walsh blocks, line buffers, colouring) must give
// the strain energy 1/2 u^T K u of the dense assembled stiffness.
TEST(FeElement, StructuredKernelMatchesDenseAssembly) {
  hvi::sim::Scene sc;
  sc.target.material = hvi::load_material("al2024");
  sc.target.thickness_m = 2e-3;
  sc.target.size_y_m = 5e-3;
  sc.target.size_z_m = 7e-3;
  sc.resolution.fe_size_m = 1e-3;
  sc.physics.near_field = hvi::sim::NearField::none;
  sc.physics.symmetry_y = false;
  for (int threads : {1, 2}) {
    hvi::sim::fe::Options opt;
    opt.threads = threads;
    hvi::sim::fe::Solver s(sc, opt);
    const auto& g = s.grid();
    ASSERT_EQ(g.nx, 4);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1e-6, 1e-6);
    std::vector<double> u(3 * g.node_count());
    for (auto& x : u) x = U(rng);
    s.set_initial_state(
        [&](double x, double y, double z) {
          const int i = static_cast<int>(std::lround((x - g.x0) / g.hx));
          const int j = static_cast<int>(std::lround((y - g.y0) / g.hy));
          const int k = static_cast<int>(std::lround((z - g.z0) / g.hz));
          const std::size_t n = g.node(i, j, k);
          return std::array<double, 3>{u[3 * n], u[3 * n + 1], u[3 * n + 2]};
        },
        {});
    s.advance(1e-12);  // the energy at the start of a step is a by-product of it
    const Lame L = al2024();
    const auto k24 = hvi::sim::fe::element_stiffness(g.hx, g.hy, g.hz, L.lambda, L.mu,
                                                     Integration::incompatible_modes, 0.0);
    double energy = 0.0;
    for (int i = 0; i < g.nx; ++i)
      for (int j = 0; j < g.ny; ++j)
        for (int k = 0; k < g.nz; ++k) {
          double ue[24];
          for (int n = 0; n < 8; ++n) {
            const std::size_t node = g.node(i + (n >> 2 & 1), j + (n >> 1 & 1), k + (n & 1));
            for (int d = 0; d < 3; ++d) ue[3 * n + d] = u[3 * node + d];
          }
          for (int r = 0; r < 24; ++r)
            for (int c = 0; c < 24; ++c) energy += 0.5 * ue[r] * k24[24 * r + c] * ue[c];
        }
    EXPECT_NEAR(s.energy().strain_j, energy, 1e-11 * energy) << threads << " threads";
  }
}

// Bending: the lowest antisymmetric Bloch mode of the plate discretised with 4
// bricks through the thickness, at kt = 0.05 (Kirchhoff theory holds to ~0.1%),
// against w = k^2 sqrt(D / (rho t)); and S0 against the plate speed.
struct BlochSpeeds {
  double a0_error, s0_error;
};
BlochSpeeds bloch_errors(Integration integ, double hz_over_t) {
  const auto m = hvi::load_material("al2024");
  const double t = 2e-3, k = 0.05 / t;
  hvi::sim::fe::Options o;
  o.integration = integ;
  const auto modes = hvi::sim::fe::bloch_modes(m, t, 4, hz_over_t * t, k, o);
  double a0 = 0, s0 = 0;
  for (const auto& md : modes) {
    if (md.omega_rad_s <= 0.0) continue;
    if (!md.symmetric && a0 == 0.0) a0 = md.omega_rad_s;
    if (md.symmetric && s0 == 0.0) s0 = md.omega_rad_s;
  }
  const double cp = m.plate_speed_m_s();
  const double a0_kirchhoff = k * k * cp * t / std::sqrt(12.0);  // k^2 sqrt(D/(rho t))
  return {a0 / a0_kirchhoff - 1.0, s0 / (cp * k) - 1.0};
}

TEST(FeElement, IncompatibleModesBendWithoutLockingAndFullIntegrationLocks) {
  const auto inc = bloch_errors(Integration::incompatible_modes, 0.25);
  const auto sel = bloch_errors(Integration::selective_shear, 0.25);
  const auto full = bloch_errors(Integration::full, 0.25);
  const auto one = bloch_errors(Integration::one_point, 0.25);
  const auto inc4 = bloch_errors(Integration::incompatible_modes, 1.0);
  const auto sel4 = bloch_errors(Integration::selective_shear, 1.0);
  const auto full4 = bloch_errors(Integration::full, 1.0);
  std::printf(
      "A0 frequency error at kt = 0.05, 4 layers; cubes-ish hz = t/4: incompatible %+.4f "
      "selective %+.4f full %+.4f one-point(0.05) %+.4f; hz = t: incompatible %+.4f "
      "selective %+.4f full %+.4f\n",
      inc.a0_error, sel.a0_error, full.a0_error, one.a0_error, inc4.a0_error, sel4.a0_error,
      full4.a0_error);
  EXPECT_LT(std::abs(inc.a0_error), 0.002);
  EXPECT_LT(std::abs(inc4.a0_error), 0.002);
  // The others miss by more: selective shear keeps the Poisson stiffening of
  // linear elements through the thickness, full integration locks (worse for
  // elongated bricks), one-point depends on the hourglass stiffness.
  EXPECT_GT(sel.a0_error, 0.005);
  EXPECT_GT(full.a0_error, 0.01);
  EXPECT_GT(full4.a0_error, 0.1);
  EXPECT_GT(std::abs(one.a0_error), 0.01);
  for (const auto& e : {inc, sel, full, one, inc4}) EXPECT_LT(std::abs(e.s0_error), 0.002);
}

}  // namespace
