// Internals of the SPH pass checked against what they stand for (issue 12).
//
// The pair pass evaluates the kernel from its own constants
// (sim/sph/pair_kernel.hpp: kernel_value, kernel_gradient_factor,
// set_kernel_constants); it must be the kernel of Eq. 13 as
// models::CubicSpline3D states it: value, dW/dr and the gradient vector agree
// to 1e-12 relative over the support, for several h.
//
// The blow-up diagnosis (sim/sph/diagnosis.hpp) names the first unusable
// quantity of the particle, every deviatoric component included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sim/models/kernel.hpp"
#include "sim/sph/diagnosis.hpp"
#include "sim/sph/pair_kernel.hpp"

namespace {

double relative_difference(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale > 0 ? std::abs(a - b) / scale : 0.0;
}

}  // namespace

TEST(SphPairKernel, AgreesWithTheModelKernelOverTheSupport) {
  namespace d = hvi::sim::sph::detail;
  for (double h : {1.3e-5, 1e-4, 1.3e-4, 6.5e-4, 1e-3, 0.02, 1.0}) {
    d::PairConstants k{};
    d::set_kernel_constants(k, h);
    const hvi::sim::models::CubicSpline3D kern{h};
    EXPECT_EQ(k.s2, kern.support() * kern.support()) << "h " << h;
    double worst_w = 0, worst_f = 0, worst_g = 0;
    // r/h from 0 to 1.99 (beyond, the pass excludes the pair by r^2 < s2),
    // with both sides of q = 1.
    for (int m = 0; m <= 1990; ++m) {
      for (double q0 : {m * 1e-3, m * 1e-3 + 3.7e-7}) {
        const double r = q0 * h;
        const double q = r * k.ih;  // as the pass computes it
        const double w = d::kernel_value(q, k.kn);
        const double f = d::kernel_gradient_factor(r, q, k.gq1, k.gq2);
        worst_w = std::max(worst_w, relative_difference(w, kern.w(r)));
        ASSERT_TRUE(std::isfinite(f)) << "h " << h << " r " << r;
        // r = 0 too (a particle and its image on a plane can coincide): the
        // outer branch, blended away, is evaluated at r = 1e-200 and stays finite.
        {
          worst_f = std::max(worst_f, relative_difference(f, kern.grad_factor(r)));
          // dW/dr = f r and the gradient vector along a slanted direction.
          worst_f = std::max(worst_f, relative_difference(f * r, kern.dw_dr(r)));
          const double dx = 0.48 * r, dy = -0.6 * r, dz = 0.64 * r;  // |(dx,dy,dz)| = r
          double g[3];
          kern.grad(dx, dy, dz, g);
          const double mine[3] = {f * dx, f * dy, f * dz};
          for (int a = 0; a < 3; ++a)
            worst_g = std::max(worst_g, relative_difference(mine[a], g[a]));
        }
      }
    }
    EXPECT_LT(worst_w, 1e-12) << "W, h " << h;
    EXPECT_LT(worst_f, 1e-12) << "1/r dW/dr, dW/dr, h " << h;
    EXPECT_LT(worst_g, 1e-12) << "grad W, h " << h;
  }
}

using hvi::sim::sph::Particles;
using hvi::sim::sph::detail::bad_quantity;

namespace {

// One particle at rest, finite and dense.
Particles one_particle() {
  Particles P;
  for (auto* v : {&P.x, &P.y, &P.z, &P.vx, &P.vy, &P.vz, &P.e, &P.p, &P.mass, &P.h, &P.eps_p,
                  &P.damage, &P.temperature, &P.x0, &P.y0, &P.z0})
    v->assign(1, 0.0);
  for (auto& c : P.s) c.assign(1, 0.0);
  P.rho.assign(1, 2700.0);
  P.material.assign(1, 1);
  return P;
}

}  // namespace

TEST(SphDiagnosisQuantity, AFiniteStateHasNoBadQuantity) {
  EXPECT_FALSE(bad_quantity(one_particle(), 0).has_value());
}

TEST(SphDiagnosisQuantity, EveryDeviatoricComponentIsNamed) {
  const char* names[] = {"deviatoric stress xx", "deviatoric stress yy", "deviatoric stress zz",
                         "deviatoric stress xy", "deviatoric stress xz", "deviatoric stress yz"};
  for (int c = 0; c < 6; ++c) {
    Particles P = one_particle();
    P.s[static_cast<std::size_t>(c)][0] = std::numeric_limits<double>::quiet_NaN();
    const auto q = bad_quantity(P, 0);
    ASSERT_TRUE(q.has_value()) << "component " << c;
    EXPECT_EQ(std::string(q->name), names[c]);
    EXPECT_TRUE(std::isnan(q->value));
  }
  // s[2] (zz) alone, infinite: the component the old message left out.
  Particles P = one_particle();
  P.s[2][0] = std::numeric_limits<double>::infinity();
  const auto q = bad_quantity(P, 0);
  ASSERT_TRUE(q.has_value());
  EXPECT_EQ(std::string(q->name), "deviatoric stress zz");
  EXPECT_EQ(q->value, std::numeric_limits<double>::infinity());
}

TEST(SphDiagnosisQuantity, DensityThenKinematicsThenStress) {
  Particles P = one_particle();
  P.s[2][0] = std::nan("");
  P.vy[0] = std::nan("");
  EXPECT_EQ(std::string(bad_quantity(P, 0)->name), "vy");
  P.rho[0] = 0.0;
  EXPECT_EQ(std::string(bad_quantity(P, 0)->name), "density");
  P = one_particle();
  P.p[0] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(std::string(bad_quantity(P, 0)->name), "pressure");
}
