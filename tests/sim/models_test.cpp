// Verification of the SPH material models against closed-form physics: kernel
// normalisation, Mie-Grueneisen on the Hugoniot (jump conditions, Eq. 6/9),
// sound speed, Steinberg-Guinan (Eq. 11), radial return, principal stresses.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/material.hpp"
#include "sim/models/eos.hpp"
#include "sim/models/failure.hpp"
#include "sim/models/kernel.hpp"
#include "sim/models/strength.hpp"

namespace m = hvi::sim::models;

namespace {

hvi::Material al2024() {
  return hvi::read_material_file(HVI_DATA_DIR "/materials/al2024.toml");
}
hvi::Material al1100() {
  return hvi::read_material_file(HVI_DATA_DIR "/materials/al1100.toml");
}

// Rotation by Euler angles (z-y-x), row-major.
void rotation(double a, double b, double c, double R[9]) {
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b),
               cc = std::cos(c), sc = std::sin(c);
  const double Rz[9] = {ca, -sa, 0, sa, ca, 0, 0, 0, 1};
  const double Ry[9] = {cb, 0, sb, 0, 1, 0, -sb, 0, cb};
  const double Rx[9] = {1, 0, 0, 0, cc, -sc, 0, sc, cc};
  double T[9] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) T[3 * i + j] += Rz[3 * i + k] * Ry[3 * k + j];
  for (int i = 0; i < 9; ++i) R[i] = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) R[3 * i + j] += T[3 * i + k] * Rx[3 * k + j];
}

m::Sym6 rotate_diag(double l0, double l1, double l2, const double R[9]) {
  const double l[3] = {l0, l1, l2};
  double A[9] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) A[3 * i + j] += R[3 * i + k] * l[k] * R[3 * j + k];
  return {A[0], A[4], A[8], A[1], A[2], A[5]};
}

}  // namespace

TEST(Kernel, IntegratesToOne) {
  const m::CubicSpline3D k{1.0};
  // Radial quadrature: 4 pi int_0^2h W r^2 dr = 1.
  double s = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * 2.0 / n;
    s += 4.0 * std::numbers::pi * k.w(r) * r * r * (2.0 / n);
  }
  EXPECT_NEAR(s, 1.0, 1e-6);
  EXPECT_EQ(k.w(2.0), 0.0);
  EXPECT_EQ(k.dw_dr(2.5), 0.0);
}

TEST(Kernel, LatticeSumIsOneAndGradientSumsVanish) {
  // Particle lattice of spacing dx: sum_j W_ij dx^3 = 1 within 1e-3 for h/dx =
  // 1.2 and >= 2; the cubic spline's lattice sum oscillates with h/dx and is
  // 0.99726 at the default 1.3 and 1.0018 at 1.5 (within 3e-3). The density
  // comes from the continuity equation, so this error does not bias the EOS.
  // sum_j grad W_ij = 0 and sum_j (x_j - x_i) (x) grad_i W_ij dx^3 = I within 2%.
  for (double ratio : {1.2, 1.3, 1.5, 2.0, 3.0}) {
    const double dx = 1e-4, h = ratio * dx;
    const m::CubicSpline3D k{h};
    double sum = 0.0, g[3] = {0, 0, 0}, M[9] = {};
    for (int i = -7; i <= 7; ++i)
      for (int j = -7; j <= 7; ++j)
        for (int l = -7; l <= 7; ++l) {
          const double d[3] = {-i * dx, -j * dx, -l * dx};  // x_i - x_j, x_i = 0
          const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
          sum += k.w(r) * dx * dx * dx;
          double gw[3];
          k.grad(d[0], d[1], d[2], gw);
          for (int a = 0; a < 3; ++a) {
            g[a] += gw[a];
            for (int b = 0; b < 3; ++b) M[3 * a + b] += -d[a] * gw[b] * dx * dx * dx;
          }
        }
    const double tol = (ratio == 1.2 || ratio >= 2.0) ? 1e-3 : 3e-3;
    EXPECT_NEAR(sum, 1.0, tol) << "h/dx = " << ratio;
    for (double c : g) EXPECT_NEAR(c * h * h * h * h, 0.0, 1e-12);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        EXPECT_NEAR(M[3 * a + b], a == b ? 1.0 : 0.0, 2e-2) << ratio << " " << a << b;
  }
}

TEST(Kernel, GradientIsAntisymmetricAndMatchesDerivative) {
  const m::CubicSpline3D k{0.13};
  const double d[3] = {0.05, -0.11, 0.07};
  double g1[3], g2[3];
  k.grad(d[0], d[1], d[2], g1);
  k.grad(-d[0], -d[1], -d[2], g2);
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(g1[a], -g2[a]);
  // Finite difference of W.
  const double eps = 1e-7;
  for (int a = 0; a < 3; ++a) {
    double dp[3] = {d[0], d[1], d[2]}, dm[3] = {d[0], d[1], d[2]};
    dp[a] += eps;
    dm[a] -= eps;
    auto W = [&](const double* v) {
      return k.w(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    };
    EXPECT_NEAR(g1[a], (W(dp) - W(dm)) / (2 * eps), 1e-6 * std::abs(k.norm() / 0.13));
  }
}

TEST(MieGruneisen, HugoniotMatchesJumpConditions) {
  for (const auto& mat : {al1100(), al2024()}) {
    const m::MieGruneisen eos = m::mie_gruneisen(mat);
    for (double up : {200.0, 1000.0, 2037.0, 4000.0, 6000.0}) {
      // Jump conditions (Eq. 6, 8) from rest: Us = c0 + s up, rho = rho0 Us/(Us-up),
      // p = rho0 Us up, e = up^2/2.
      const double us = eos.c0 + eos.s * up;
      const double rho = eos.rho0 * us / (us - up);
      const double pj = eos.rho0 * us * up;
      EXPECT_NEAR(m::hugoniot_pressure(eos, rho), pj, 1e-10 * pj) << up;
      EXPECT_NEAR(m::hugoniot_energy(eos, rho), 0.5 * up * up, 1e-10 * up * up) << up;
      // The EOS at (rho, e_H) is on the Hugoniot: the thermal term with the
      // right sign and Gamma = Gamma0 rho0 / rho.
      const double eh = m::hugoniot_energy(eos, rho);
      EXPECT_NEAR(m::evaluate(eos, rho, eh).p, pj, 1e-10 * pj) << up;
      // Heating adds pressure: p(rho, e) - p(rho, 0) = Gamma0 rho0 e.
      EXPECT_NEAR(m::evaluate(eos, rho, eh).p - m::evaluate(eos, rho, 0.0).p,
                  eos.gamma0 * eos.rho0 * eh, 1e-9 * pj);
    }
  }
  // DESIGN.md reference: Al 2024 at up = 2037 m/s: Us = 8108 m/s, P = 46.0 GPa.
  const m::MieGruneisen t = m::mie_gruneisen(al2024());
  const double us = t.c0 + t.s * 2037.0;
  EXPECT_NEAR(us, 8108.0, 2.0);
  EXPECT_NEAR(m::hugoniot_pressure(t, t.rho0 * us / (us - 2037.0)), 46.0e9, 0.1e9);
}

TEST(MieGruneisen, SoundSpeedIsTheIsentropicDerivative) {
  const m::MieGruneisen eos = m::mie_gruneisen(al2024());
  for (double ratio : {0.9, 0.97, 1.0 + 1e-9, 1.1, 1.3, 1.5}) {
    for (double e : {0.0, 1e5, 2e6}) {
      const double rho = ratio * eos.rho0;
      const double dr = 1e-6 * rho, dE = 1e-3 * (1.0 + e);
      const double dpdr =
          (m::evaluate(eos, rho + dr, e).p - m::evaluate(eos, rho - dr, e).p) / (2 * dr);
      const double dpde =
          (m::evaluate(eos, rho, e + dE).p - m::evaluate(eos, rho, e - dE).p) / (2 * dE);
      const auto r = m::evaluate(eos, rho, e);
      const double c2 = std::max(dpdr + r.p / (rho * rho) * dpde, 1e-2 * eos.c0 * eos.c0);
      EXPECT_NEAR(r.c2, c2, 1e-5 * c2) << ratio << " " << e;
    }
  }
  EXPECT_NEAR(m::evaluate(eos, eos.rho0, 0.0).c2, eos.c0 * eos.c0, 1e-9 * eos.c0 * eos.c0);
}

TEST(MieGruneisen, TensionBranchIsLinear) {
  const m::MieGruneisen eos = m::mie_gruneisen(al1100());
  const double rho = 0.95 * eos.rho0, e = 3e4;
  const auto r = m::evaluate(eos, rho, e);
  EXPECT_NEAR(r.p, eos.rho0 * eos.c0 * eos.c0 * (-0.05) + eos.gamma0 * eos.rho0 * e, 1.0);
  EXPECT_LT(r.p, 0.0);
  // Continuous across rho0.
  EXPECT_NEAR(m::evaluate(eos, eos.rho0 * (1 + 1e-12), e).p,
              m::evaluate(eos, eos.rho0 * (1 - 1e-12), e).p, 1.0);
  // Extreme compression stays finite and monotonic.
  const double p1 = m::evaluate(eos, eos.rho0 / (1 - 0.95 / eos.s), 0.0).p;
  const double p2 = m::evaluate(eos, eos.rho0 / (1 - 1.2 / eos.s), 0.0).p;
  EXPECT_TRUE(std::isfinite(p2));
  EXPECT_GT(p2, p1);
}

TEST(LinearEos, PressureAndSoundSpeed) {
  const m::LinearEos eos = m::linear_eos(al2024());
  const auto r = m::evaluate(eos, 1.001 * eos.rho0, 1e6);
  EXPECT_NEAR(r.p, al2024().bulk_modulus_pa() * 1e-3, 1e-6 * r.p);
  EXPECT_DOUBLE_EQ(r.c2, eos.c0 * eos.c0);
}

TEST(SteinbergGuinan, ModulusAndYieldAtKnownState) {
  const m::SteinbergGuinan sg = m::steinberg_guinan(al1100());
  // Reference state.
  auto r = m::evaluate(sg, 0.0, 1.0, 300.0, 0.0, true);
  EXPECT_DOUBLE_EQ(r.G, 27.1e9);
  EXPECT_DOUBLE_EQ(r.Y, 40e6);
  // p = 10 GPa, eta = 1.1, T = 500 K, eps_p = 0 (hand-computed from Table 1):
  // p eta^-1/3 = 9.6873e9; G = 27.1e9 + 1.767 * 9.6873e9 - 16.69e6 * 200 = 40.879e9;
  // Y = 40e6 [1 + 0.002608/40e6 * 9.6873e9 - 16.69e6/27.1e9 * 200] = 60.34e6.
  r = m::evaluate(sg, 10e9, 1.1, 500.0, 0.0, true);
  EXPECT_NEAR(r.G, 40.879e9, 0.005e9);
  EXPECT_NEAR(r.Y, 60.34e6, 0.02e6);
  // Athermal evaluation drops the temperature term only.
  const auto r0 = m::evaluate(sg, 10e9, 1.1, 500.0, 0.0, false);
  EXPECT_NEAR(r0.G - r.G, 16.69e6 * 200, 1.0);
  // Melt: G = Y = 0 at T >= Tmelt; not when thermal softening is off.
  r = m::evaluate(sg, 10e9, 1.1, 1220.0, 0.0, true);
  EXPECT_EQ(r.G, 0.0);
  EXPECT_EQ(r.Y, 0.0);
  EXPECT_GT(m::evaluate(sg, 10e9, 1.1, 1300.0, 0.0, false).Y, 0.0);
  // Deep tension clamps at zero instead of going negative.
  EXPECT_EQ(m::evaluate(sg, -50e9, 0.8, 300.0, 0.0, true).G, 0.0);
}

TEST(SteinbergGuinan, WorkHardeningIsCappedAtYmax) {
  const m::SteinbergGuinan sg = m::steinberg_guinan(al1100());
  // eps_p = 0.01: 40 MPa * (1 + 4)^0.27 = 61.77 MPa.
  EXPECT_NEAR(m::work_hardened_yield(sg, 0.01), 40e6 * std::pow(5.0, 0.27), 1.0);
  EXPECT_NEAR(m::work_hardened_yield(sg, 0.01), 61.77e6, 0.01e6);
  // eps_p = 100: 40 MPa * 40001^0.27 = 700 MPa > Ymax = 480 MPa.
  EXPECT_DOUBLE_EQ(m::work_hardened_yield(sg, 100.0), 480e6);
  EXPECT_DOUBLE_EQ(m::evaluate(sg, 0.0, 1.0, 300.0, 100.0, true).Y, 480e6);
}

TEST(Strength, RadialReturnLandsOnTheYieldSurface) {
  const double Y = 260e6, G = 28.6e9;
  m::Sym6 s = {300e6, -100e6, -200e6, 150e6, -80e6, 40e6};
  const m::Sym6 s0 = s;
  const double j0 = m::von_mises(s);
  ASSERT_GT(j0, Y);
  const double dep = m::radial_return(s, Y, G);
  EXPECT_NEAR(m::von_mises(s), Y, 1e-6);
  EXPECT_NEAR(dep, (j0 - Y) / (3 * G), 1e-15);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(s[k] / s0[k], Y / j0, 1e-12);
  // Inside the surface: unchanged.
  m::Sym6 e = {1e6, -1e6, 0, 0, 0, 0};
  EXPECT_EQ(m::radial_return(e, Y, G), 0.0);
  EXPECT_EQ(e[0], 1e6);
  // Melted (Y = 0): no deviatoric stress.
  m::radial_return(e, 0.0, 0.0);
  EXPECT_EQ(m::von_mises(e), 0.0);
}

TEST(Strength, JaumannRate) {
  const double G = 28.6e9;
  const m::Sym6 s = {300e6, -100e6, -200e6, 150e6, -80e6, 40e6};
  // Pure spin (antisymmetric L): the rate is a rotation, s:ds = 0, and it
  // equals W s - s W computed directly.
  const double L[9] = {0, 2.0, -1.0, -2.0, 0, 0.5, 1.0, -0.5, 0};
  const m::Sym6 r = m::jaumann_rate(s, L, G);
  EXPECT_NEAR(m::ddot(s, r), 0.0, 1e-6 * m::ddot(s, s));
  const double S[9] = {s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2]};
  double W[9];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) W[3 * a + b] = 0.5 * (L[3 * a + b] - L[3 * b + a]);
  double ref[9] = {};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c)
        ref[3 * a + b] += W[3 * a + c] * S[3 * c + b] - S[3 * a + c] * W[3 * c + b];
  const double got[9] = {r[0], r[3], r[4], r[3], r[1], r[5], r[4], r[5], r[2]};
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(got[k], ref[k], 1e-6 * 300e6);
  // Pure stretching of an unstressed body: 2 G (D - tr D / 3).
  const double Ls[9] = {3.0, 0, 0, 0, 0, 0, 0, 0, 0};
  const m::Sym6 r2 = m::jaumann_rate(m::Sym6{}, Ls, G);
  EXPECT_NEAR(r2[0], 2 * G * 2.0, 1e-3);
  EXPECT_NEAR(r2[1], -2 * G * 1.0, 1e-3);
}

TEST(Failure, PrincipalStressesOfARotatedDiagonalTensor) {
  double R[9];
  rotation(0.3, -1.1, 2.2, R);
  const m::Sym6 a = rotate_diag(3e8, -1e8, 2e8, R);
  const auto e = m::principal_stresses(a);
  EXPECT_NEAR(e[0], 3e8, 1e-3);
  EXPECT_NEAR(e[1], 2e8, 1e-3);
  EXPECT_NEAR(e[2], -1e8, 1e-3);
  // Repeated eigenvalues and the isotropic case.
  const auto iso = m::principal_stresses({5.0, 5.0, 5.0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(iso[0], 5.0);
  const auto rep = m::principal_stresses(rotate_diag(2.0, 2.0, -1.0, R));
  // A double root costs the trigonometric form half the digits (acos near 1).
  EXPECT_NEAR(rep[0], 2.0, 1e-7);
  EXPECT_NEAR(rep[1], 2.0, 1e-7);
  EXPECT_NEAR(rep[2], -1.0, 1e-7);
}

TEST(Failure, MaximumPrincipalTensileCriterion) {
  const m::PrincipalStressFailure f = m::principal_stress_failure(al2024());
  EXPECT_DOUBLE_EQ(f.failure_stress, 400e6);
  double R[9];
  rotation(0.7, 0.4, -0.2, R);
  // Principal 450 MPa in a rotated frame: every component is below 400 MPa but
  // the criterion fires.
  const m::Sym6 a = rotate_diag(450e6, -300e6, 100e6, R);
  for (int k = 0; k < 3; ++k) EXPECT_LT(a[k], 400e6);
  EXPECT_TRUE(m::fails(f, a));
  EXPECT_FALSE(m::fails(f, rotate_diag(350e6, -300e6, 100e6, R)));
  // Hydrostatic compression never fails.
  EXPECT_FALSE(m::fails(f, {-5e9, -5e9, -5e9, 0, 0, 0}));
  EXPECT_FALSE(m::fails(m::NoFailure{}, a));
}

TEST(Failure, PrincipalDirectionAndCrackTraction) {
  double R[9];
  rotation(0.5, -0.8, 1.3, R);
  // Principal axes are the columns of R; the largest (450 MPa) is column 0.
  const m::Sym6 a = rotate_diag(450e6, -300e6, 100e6, R);
  const auto n = m::max_principal_direction(a);
  const double dot = n[0] * R[0] + n[1] * R[3] + n[2] * R[6];
  EXPECT_NEAR(std::abs(dot), 1.0, 1e-12);
  // Double root at the top: any unit vector of the plane of columns 0 and 1.
  const auto nd = m::max_principal_direction(rotate_diag(2e8, 2e8, -1e8, R));
  const double out = nd[0] * R[2] + nd[1] * R[5] + nd[2] * R[8];
  EXPECT_NEAR(nd[0] * nd[0] + nd[1] * nd[1] + nd[2] * nd[2], 1.0, 1e-12);
  EXPECT_NEAR(out, 0.0, 1e-6);
  // An open crack across n carries no traction on its faces; the stresses in
  // its plane (here the two other principal values) are unchanged.
  const m::Sym6 c = m::through_crack(a, n);
  const double t[3] = {c[m::XX] * n[0] + c[m::XY] * n[1] + c[m::XZ] * n[2],
                       c[m::XY] * n[0] + c[m::YY] * n[1] + c[m::YZ] * n[2],
                       c[m::XZ] * n[0] + c[m::YZ] * n[1] + c[m::ZZ] * n[2]};
  for (double ti : t) EXPECT_NEAR(ti, 0.0, 1e-4);
  const auto e = m::principal_stresses(c);
  EXPECT_NEAR(e[0], 100e6, 1e-3);
  EXPECT_NEAR(e[1], 0.0, 1e-3);
  EXPECT_NEAR(e[2], -300e6, 1e-3);
  // Shear on a tilted open crack is removed too: uniaxial tension along x
  // across a crack at 45 degrees leaves no traction on it.
  const double r2 = std::sqrt(0.5);
  const m::Sym6 u = m::through_crack({4e8, 0, 0, 0, 0, 0}, {r2, r2, 0.0});
  EXPECT_NEAR(u[m::XX] * r2 + u[m::XY] * r2, 0.0, 1e-3);
  EXPECT_NEAR(u[m::XY] * r2 + u[m::YY] * r2, 0.0, 1e-3);
  // A closed crack (compression across it) carries the full stress.
  const m::Sym6 comp{-4e8, 1e8, 0, 5e7, 0, 0};
  const m::Sym6 cc = m::through_crack(comp, {1.0, 0.0, 0.0});
  for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(cc[k], comp[k]);
}
