// SPH-FE tie, the longer study behind docs/tie.md: reflection of a plane elastic
// pulse at the tied interface vs particle spacing, element size, cross-section
// (bar or plate strip), the cut-out rule, the kernel correction and with the FE slowed to the
// SPH strip's speed (tests/sim/tie_bar.hpp has the set-up). Run:
//   build/release/tests/sim_heavy_tests --gtest_filter='TieHeavy*'
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "tests/sim/tie_bar.hpp"

namespace {

using hvi::sim::tie_test::BarResult;
using hvi::sim::tie_test::BarSetup;
using hvi::sim::tie_test::plane_pulse_bar;

BarResult run(const BarSetup& c) {
  const BarResult b = plane_pulse_bar(c);
  std::printf(
      "| %.2f | %.2f | %s %.0f x %.0f | %s | %.2f | %s | %.1f %% | %.3f | %.2f | %.1e | %.2e |\n",
      c.dx * 1e3, c.el * 1e3, c.plate ? "plate strip" : "bar", c.w * 1e3, c.t * 1e3,
      c.edges ? "edges" : "inset", c.fe_speed_scale, c.kernel_correction ? "yes" : "no",
      100 * b.reflected / b.incident, b.transmitted, b.delay_s * 1e6, b.dp_rel, b.de_rel);
  std::fflush(stdout);
  EXPECT_LT(b.dp_rel, 1e-12);
  return b;
}

double reflection(const BarSetup& c) {
  const BarResult b = run(c);
  return b.reflected / b.incident;
}

BarSetup bar(double dx, double el, double w, double t) {
  BarSetup b;
  b.dx = dx, b.el = el, b.w = w, b.t = t;
  return b;
}

// The reflection falls as the SPH strip gets more particle layers (its speed deficit
// shrinks) and with the kernel correction; the cut-out by tie::hole_edges removes the
// overlap of FE elements and free particles that the inset rule leaves when el > dx.
TEST(TieHeavy, ReflectionVsResolutionAndImpedance) {
  std::printf(
      "| dx mm | el mm | strip mm (w x t) | cut-out | FE speed scale | kernel correction | "
      "reflected | transmitted | SPH delay us | dP | dE/E |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  auto with = [](BarSetup b, auto&& change) {
    change(b);
    return b;
  };
  const auto kc = [](BarSetup& b) { b.kernel_correction = true; };
  const auto inset = [](BarSetup& b) { b.edges = false; };
  const auto plate = [](BarSetup& b) { b.plate = true, b.w = 12e-3; };
  const BarResult coarse_run = run(bar(0.5e-3, 0.5e-3, 3e-3, 2e-3));
  const BarResult fine_run = run(bar(0.25e-3, 0.5e-3, 3e-3, 2e-3));
  const double coarse = coarse_run.reflected / coarse_run.incident;
  const double fine = fine_run.reflected / fine_run.incident;
  const double fine_fe = reflection(bar(0.25e-3, 0.25e-3, 3e-3, 2e-3));
  const double thick = reflection(bar(0.5e-3, 0.5e-3, 6e-3, 6e-3));
  const double matched = reflection(
      with(bar(0.5e-3, 0.5e-3, 3e-3, 2e-3), [](BarSetup& b) { b.fe_speed_scale = 0.8; }));
  const BarResult kc_run = run(with(bar(0.5e-3, 0.5e-3, 3e-3, 2e-3), kc));
  const double kc_coarse = kc_run.reflected / kc_run.incident;
  const double kc_fine = reflection(with(bar(0.25e-3, 0.5e-3, 3e-3, 2e-3), kc));
  const double kc_thick = reflection(with(bar(0.5e-3, 0.5e-3, 6e-3, 6e-3), kc));
  // The default scene's resolution: 0.4 mm particles, 1 mm elements.
  const BarSetup dflt = bar(0.4e-3, 1e-3, 3e-3, 2e-3);
  const double d_inset = reflection(with(dflt, inset));
  const double d_edges = reflection(dflt);
  const double d_plate_inset = reflection(with(with(dflt, plate), inset));
  const double d_plate = reflection(with(dflt, plate));
  const double d_plate_kc = reflection(with(with(dflt, plate), kc));
  // Printed rows only: el = dx at the default spacing, and the paper's resolution.
  run(with(with(bar(0.4e-3, 0.4e-3, 3e-3, 2e-3), plate), kc));
  run(with(bar(0.2e-3, 0.5e-3, 3e-3, 2e-3), plate));
  EXPECT_LT(fine, coarse);
  EXPECT_LT(fine_fe, coarse);
  EXPECT_LT(thick, 0.6 * coarse);  // 12 layers instead of 4
  EXPECT_LT(matched, coarse);
  EXPECT_LT(fine_run.delay_s, coarse_run.delay_s);
  // The correction removes the SPH strip's speed deficit and most of the reflection.
  EXPECT_LT(kc_coarse, 0.65 * coarse);  // 12.4 % against 20.5 %
  EXPECT_LT(kc_run.delay_s, 0.2 * coarse_run.delay_s);
  EXPECT_LT(kc_fine, kc_coarse);
  EXPECT_LT(kc_thick, thick);
  // The overlap of FE and free particles that the inset rule leaves at el = 2.5 dx.
  EXPECT_GT(d_inset, 1.5 * d_edges);
  EXPECT_GT(d_plate_inset, 2.0 * d_plate);
  EXPECT_LT(d_plate_kc, d_plate);
}

}  // namespace
