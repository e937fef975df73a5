// Internals of the SPH pass checked against what they stand for (issue 12).
//
// The blow-up diagnosis (sim/sph/diagnosis.hpp) names the first unusable
// quantity of the particle, every deviatoric component included.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "sim/sph/diagnosis.hpp"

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
