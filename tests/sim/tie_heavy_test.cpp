// SPH-FE tie, the longer study behind docs/tie.md: reflection of a plane elastic
// pulse at the tied interface vs particle spacing, element size, cross-section
// (number of SPH layers) and with the FE slowed to the SPH strip's speed
// (tests/sim/tie_bar.hpp has the set-up). Run:
//   build/tie/tests/sim_heavy_tests --gtest_filter='TieHeavy*'
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "tests/sim/tie_bar.hpp"

namespace {

using hvi::sim::tie_test::BarResult;
using hvi::sim::tie_test::plane_pulse_bar;

struct Case {
  double dx, el, w, t, scale;
  bool corrected = false;
};

BarResult run(const Case& c) {
  const BarResult b = plane_pulse_bar(c.dx, c.el, c.w, c.t, c.scale, c.corrected);
  std::printf("| %.2f | %.2f | %.0f x %.0f | %.2f | %s | %.1f %% | %.3f | %.3f | %.1e | %.2e |\n",
              c.dx * 1e3, c.el * 1e3, c.w * 1e3, c.t * 1e3, c.scale, c.corrected ? "yes" : "no",
              100 * b.reflected / b.incident, b.transmitted, b.delay_s * 1e6, b.dp_rel, b.de_rel);
  std::fflush(stdout);
  return b;
}

// The reflection falls as the SPH strip gets more particle layers (its speed
// deficit shrinks); matching the FE's speed to the SPH strip lowers it further,
// i.e. most of the reflection is the SPH strip's own impedance, not the tie.
TEST(TieHeavy, ReflectionVsResolutionAndImpedance) {
  std::printf(
      "| dx mm | el mm | bar mm | FE speed scale | kernel correction | reflected | transmitted | "
      "SPH delay us | dP | dE/E |\n|---|---|---|---|---|---|---|---|---|---|\n");
  const BarResult coarse = run({0.5e-3, 0.5e-3, 3e-3, 2e-3, 1.0});
  const BarResult fine = run({0.25e-3, 0.5e-3, 3e-3, 2e-3, 1.0});
  const BarResult fine_fe = run({0.25e-3, 0.25e-3, 3e-3, 2e-3, 1.0});
  const BarResult coarse_el = run({0.5e-3, 1e-3, 3e-3, 2e-3, 1.0});
  const BarResult thick = run({0.5e-3, 0.5e-3, 6e-3, 6e-3, 1.0});
  const BarResult matched = run({0.5e-3, 0.5e-3, 3e-3, 2e-3, 0.8});
  const BarResult kc = run({0.5e-3, 0.5e-3, 3e-3, 2e-3, 1.0, true});
  const BarResult kc_fine = run({0.25e-3, 0.5e-3, 3e-3, 2e-3, 1.0, true});
  const BarResult kc_thick = run({0.5e-3, 0.5e-3, 6e-3, 6e-3, 1.0, true});
  auto r = [](const BarResult& b) { return b.reflected / b.incident; };
  EXPECT_LT(r(fine), r(coarse));
  EXPECT_LT(r(fine_fe), r(coarse));
  EXPECT_LT(r(thick), 0.6 * r(coarse));  // 12 layers instead of 4
  EXPECT_LT(r(matched), r(coarse));
  EXPECT_GT(r(coarse_el), r(coarse));  // the FE hole edge off the particle boundary
  EXPECT_LT(fine.delay_s, coarse.delay_s);
  // The correction removes the SPH strip's speed deficit and most of the
  // reflection at every resolution.
  EXPECT_LT(r(kc), 0.6 * r(coarse));
  EXPECT_LT(r(kc_fine), r(kc));
  EXPECT_LT(r(kc_thick), r(thick));
  EXPECT_LT(kc.delay_s, 0.2 * coarse.delay_s);
  for (const BarResult* b :
       {&coarse, &fine, &fine_fe, &coarse_el, &thick, &matched, &kc, &kc_fine, &kc_thick})
    EXPECT_LT(b->dp_rel, 1e-12);
}

}  // namespace
