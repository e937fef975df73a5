// FE sub-cycling in the tie (time.fe_subcycling, sim/tie/coupled.hpp): the FE at its own
// stable step with the SPH sub-stepping inside it. Momentum across the interface is conserved
// to round-off (the band's impulse is handed over exactly); the FE takes fewer steps than the
// SPH; a coupled impact run stays stable with its energy balanced; and the same impact with
// and without sub-cycling agrees in the near field.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/scene.hpp"
#include "sim/simulate.hpp"
#include "sim/tie/coupled.hpp"
#include "tests/sim/tie_small_scene.hpp"

namespace {

using namespace hvi::sim;

Scene small_scene(bool subcycling) {
  return test::small_scene({std::string("time.fe_subcycling=") + (subcycling ? "true" : "false")});
}

TEST(TieSubcycling, MomentumIsConservedToRoundOffAndTheFeStepsLess) {
  const Scene s = small_scene(true);
  sph::Solver probe(s);
  sph::Solver sph(s);
  fe::Options fo;
  fo.hole_inset_m = tie::hole_inset_m(s, probe);
  fe::Solver fe(s, fo);
  tie::Coupled c(sph, fe, true);
  ASSERT_TRUE(c.subcycling());
  ASSERT_GT(c.driven(), 0u);
  EXPECT_EQ(c.stable_dt(), fe.stable_dt());  // fraction 1: at the FE's limit
  const auto p0 = c.momentum();
  const double scale = std::sqrt(p0[0] * p0[0] + p0[1] * p0[1] + p0[2] * p0[2]);
  double max_dev = 0.0, max_force = 0.0;
  for (int n = 0; n < 60; ++n) {
    c.advance(0.9 * c.stable_dt());
    const auto p = c.momentum();
    for (int d = 0; d < 3; ++d) max_dev = std::max(max_dev, std::abs(p[d] - p0[d]) / scale);
    for (double f : sph.driven_forces()) max_force = std::max(max_force, std::abs(f));
  }
  std::printf("sub-cycled tie: %zu SPH steps in %zu FE steps, max |dP|/|P0| = %.2e\n", sph.steps(),
              fe.steps(), max_dev);
  EXPECT_GT(max_force, 0.0);
  EXPECT_LT(max_dev, 1e-11);
  EXPECT_GT(sph.steps(), 2 * fe.steps());  // the point of it
  EXPECT_NEAR(sph.time(), fe.time(), 1e-15);
}

TEST(TieSubcycling, ImpactRunIsStableBalancedAndAgreesWithTheSingleRateRun) {
  SimulateOptions o;
  o.progress = false;
  o.threads = 1;
  const auto single = simulate(small_scene(false), o);
  const auto sub = simulate(small_scene(true), o);
  ASSERT_TRUE(sub.stop_reason.empty()) << sub.stop_reason;
  std::printf(
      "single-rate: %zu steps, energy %.2e; sub-cycled: %zu FE steps, %zu SPH steps, "
      "energy %.2e\n",
      single.steps, single.energy_error, sub.fe_steps, sub.sph_steps, sub.energy_error);
  EXPECT_LT(sub.energy_error, 4e-3);  // measured 2.1e-3 (single-rate 2.2e-4)
  EXPECT_LT(sub.fe_steps * 2, sub.sph_steps);
  EXPECT_NE(std::find(sub.effects.begin(), sub.effects.end(), "fe_subcycling"), sub.effects.end());
  EXPECT_EQ(std::find(single.effects.begin(), single.effects.end(), "fe_subcycling"),
            single.effects.end());
  // The FE-side sensors see the same wave: peak strains within 5 %.
  ASSERT_EQ(single.sensors.size(), sub.sensors.size());
  for (std::size_t k = 0; k < single.sensors.size(); ++k) {
    double a = 0.0, b = 0.0;
    for (double v : single.sensors[k].top.eps_path) a = std::max(a, std::abs(v));
    for (double v : sub.sensors[k].top.eps_path) b = std::max(b, std::abs(v));
    std::printf("  %s peak strain %.4e single-rate, %.4e sub-cycled\n",
                single.sensors[k].id.c_str(), a, b);
    EXPECT_GT(a, 1e-6);
    EXPECT_NEAR(b / a, 1.0, 0.05) << single.sensors[k].id;
  }
}

}  // namespace
