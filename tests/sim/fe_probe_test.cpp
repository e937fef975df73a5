// fe::Solver::probe (sim/fe/probe.hpp): strain, stress and velocity at a point,
// valid = false without an exception where the FE does not cover it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "core/material.hpp"
#include "sim/fe/solver.hpp"

namespace {

using hvi::sim::Scene;
using hvi::sim::fe::PointSample;
using hvi::sim::fe::Solver;

// 10 x 12 x 2 mm, 1 mm elements in-plane, 4 layers (the mid-plane x = 0 is a node plane).
Scene probe_plate() {
  Scene s;
  s.target.material = hvi::load_material("al2024");
  s.target.size_y_m = 10e-3;
  s.target.size_z_m = 12e-3;
  s.target.thickness_m = 2e-3;
  s.resolution.fe_size_m = 1e-3;
  s.physics.near_field = hvi::sim::NearField::none;
  s.physics.far_field = hvi::sim::FarField::fe;
  s.physics.symmetry_y = false;
  s.physics.symmetry_z = false;
  return s;
}

// u = u0 + E x and v = v0 + V x, with E not symmetric (a rotation part the
// strain must not see).
constexpr double kE[3][3] = {{1e-3, 2e-4, -3e-4}, {-1e-4, -5e-4, 4e-4}, {6e-4, 1e-4, 7e-4}};
constexpr double kV[3][3] = {{2.0, -1.0, 0.5}, {0.3, 1.5, -2.0}, {1.0, 0.2, -0.7}};
constexpr std::array<double, 3> kU0{1e-6, -2e-6, 3e-6}, kV0{1.0, -2.0, 0.5};

std::array<double, 3> affine(const std::array<double, 3>& c, const double (&m)[3][3], double x,
                             double y, double z) {
  std::array<double, 3> out;
  for (int r = 0; r < 3; ++r) out[r] = c[r] + m[r][0] * x + m[r][1] * y + m[r][2] * z;
  return out;
}

Solver uniform_strain_plate() {
  Solver s(probe_plate());
  s.set_initial_state([](double x, double y, double z) { return affine(kU0, kE, x, y, z); },
                      [](double x, double y, double z) { return affine(kV0, kV, x, y, z); });
  return s;
}

void expect_uniform_field(const PointSample& p, double x, double y, double z) {
  ASSERT_TRUE(p.valid) << x << " " << y << " " << z;
  const auto m = hvi::load_material("al2024");
  const double mu = m.shear_modulus_pa, lambda = m.bulk_modulus_pa() - 2.0 * mu / 3.0;
  const int row[6] = {0, 1, 2, 0, 0, 1}, col[6] = {0, 1, 2, 1, 2, 2};
  const double tr = kE[0][0] + kE[1][1] + kE[2][2];
  for (int c = 0; c < 6; ++c) {
    const double eps = 0.5 * (kE[row[c]][col[c]] + kE[col[c]][row[c]]);
    const double sig = 2.0 * mu * eps + (row[c] == col[c] ? lambda * tr : 0.0);
    EXPECT_NEAR(p.strain[c], eps, 1e-12) << c;
    EXPECT_NEAR(p.stress[c], sig, 1e-12 * mu) << c;
  }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(p.displacement_gradient[3 * a + b], kE[a][b], 1e-12);
  const auto u = affine(kU0, kE, x, y, z), v = affine(kV0, kV, x, y, z);
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(p.displacement[r], u[r], 1e-15) << r;
    EXPECT_NEAR(p.velocity[r], v[r], 1e-12) << r;
  }
  EXPECT_NEAR(p.p, -(3.0 * lambda + 2.0 * mu) * tr / 3.0, 1e-12 * mu);
  EXPECT_NEAR(p.rho, m.density_kg_m3 / (1.0 + tr), 1e-9);
}

TEST(FeProbe, ReadsAUniformStrainFieldInsideAnElement) {
  const Solver s = uniform_strain_plate();
  for (const auto& [x, y, z] : {std::array<double, 3>{-0.3e-3, 1.37e-3, -2.71e-3},
                                {0.77e-3, -4.2e-3, 5.55e-3},
                                {-0.91e-3, 3.3e-3, 0.45e-3}}) {
    EXPECT_EQ(s.find_probe(x, y, z).cells.size(), 1u);
    expect_uniform_field(s.probe(x, y, z), x, y, z);
  }
}

// On an element face, edge or node the reading is the mean of the elements
// meeting there; on the plate's own faces only the elements inside count.
TEST(FeProbe, OnAFaceEdgeOrNodeReadsTheElementsMeetingThere) {
  const Solver s = uniform_strain_plate();
  struct Case {
    double x, y, z;
    std::size_t cells;
  };
  for (const Case& c : {Case{-0.3e-3, 1e-3, 0.45e-3, 2},  // on a y face
                        Case{0.0, 1.3e-3, 0.45e-3, 2},    // on the mid-plane (a node plane)
                        Case{0.0, 1e-3, 2e-3, 8},         // on a node
                        Case{-1e-3, 1.3e-3, 0.45e-3, 1},  // on the front face
                        Case{1e-3, 5e-3, 6e-3, 1}}) {     // the plate's back corner
    EXPECT_EQ(s.find_probe(c.x, c.y, c.z).cells.size(), c.cells) << c.x << " " << c.y << " " << c.z;
    expect_uniform_field(s.probe(c.x, c.y, c.z), c.x, c.y, c.z);
  }
}

// A kink on an element face (u_x = |y - 1 mm|): either element alone reads a
// slope of -1 or +1; the face reads their mean, 0.
TEST(FeProbe, OnAFaceAveragesAKink) {
  Solver s(probe_plate());
  s.set_initial_state(
      [](double, double y, double) {
        return std::array<double, 3>{1e-3 * std::abs(y - 1e-3), 0, 0};
      },
      {});
  EXPECT_NEAR(s.probe(0.2e-3, 0.5e-3, 0.3e-3).displacement_gradient[1], -1e-3, 1e-15);
  EXPECT_NEAR(s.probe(0.2e-3, 1.5e-3, 0.3e-3).displacement_gradient[1], 1e-3, 1e-15);
  EXPECT_NEAR(s.probe(0.2e-3, 1e-3, 0.3e-3).displacement_gradient[1], 0.0, 1e-15);
}

TEST(FeProbe, OutsideThePlateIsNotValidAndThrowsNothing) {
  const Solver s = uniform_strain_plate();
  for (const auto& [x, y, z] : {std::array<double, 3>{0.0, 5.1e-3, 0.0},  // beyond the y edge
                                {0.0, 0.0, -6.2e-3},                      // beyond the z edge
                                {1.2e-3, 0.0, 0.0},                       // behind the back face
                                {-1.0001e-3, 0.0, 0.0}}) {                // before the front face
    PointSample p;
    EXPECT_NO_THROW(p = s.probe(x, y, z));
    EXPECT_FALSE(p.valid);
    EXPECT_FALSE(s.find_probe(x, y, z).covered());
    for (int c = 0; c < 6; ++c) EXPECT_EQ(p.stress[c], 0.0);
    EXPECT_EQ(p.velocity[0], 0.0);
    EXPECT_EQ(p.rho, 0.0);
  }
}

// The cut-out (the SPH region) is not the FE's: not valid there; valid just
// outside it.
TEST(FeProbe, InTheCutOutIsNotValid) {
  Scene sc = probe_plate();
  sc.physics.near_field = hvi::sim::NearField::sph;
  sc.resolution.sph_region_y_m = 4e-3;
  sc.resolution.sph_region_z_m = 4e-3;
  const Solver s(sc);
  ASSERT_TRUE(s.grid().has_hole());
  EXPECT_FALSE(s.probe(0.0, 0.0, 0.0).valid);
  EXPECT_FALSE(s.probe(0.5e-3, 1.5e-3, -1.5e-3).valid);
  EXPECT_TRUE(s.probe(0.5e-3, 2.5e-3, 0.0).valid);
  // On the cut-out's edge only the element outside it counts.
  EXPECT_EQ(s.find_probe(0.3e-3, 2e-3, 0.3e-3).cells.size(), 1u);
}

}  // namespace
