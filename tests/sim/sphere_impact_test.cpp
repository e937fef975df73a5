// Sphere on plate, SPH only, coarse (default scene with far_field = none): a
// 3 mm Al 1100 sphere at 4117 m/s perforates the 2 mm Al 2024 plate. Checks:
// the run ends without NaN (a NumericalError would throw), the plate is
// perforated, the hole diameter is within 30% of Maiden's empirical law
// (an order-of-magnitude check, ~6.9 mm; the default scene's plate fails at a
// spall strength, see below), the total energy drifts under 1%, and
// the shock speed along the Table 2 gauge line falls from well above the bulk
// speed near the spot towards the bulk speed by 8 mm (Figure 3's trend).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "tests/release_only.hpp"

#include "sim/hugoniot.hpp"
#include "sim/scene.hpp"
#include "sim/simulate.hpp"

namespace {

using namespace hvi::sim;

struct Run {
  Scene scene;
  SimulationSummary s;
};

const Run& coarse_run() {
  static const Run run = [] {
    Run r;
    r.scene = load_scene(std::filesystem::path(HVI_DATA_DIR) / "scenes" / "default.toml",
                         {"physics.far_field=none", "time.end_s=12e-6",
                          "resolution.sph_region_y_m=0.02", "resolution.sph_region_z_m=0.02"});
    SimulateOptions o;
    o.progress = false;
    r.s = simulate(r.scene, o);
    return r;
  }();
  return run;
}

TEST(SphereImpact, CoarseSphOnlyPerforatesAndTheShockDecaysToTheBulkSpeed) {
  const auto& scene = coarse_run().scene;
  const auto& s = coarse_run().s;
  ASSERT_FALSE(s.interrupted);
  EXPECT_NEAR(s.end_time_s, 12e-6, 1e-12);
  EXPECT_LT(s.energy_error, 0.01);
  EXPECT_TRUE(s.perforated);
  ASSERT_TRUE(s.hole_diameter_m.has_value());
  ASSERT_TRUE(s.maiden_hole_diameter_m.has_value());
  const double ratio = *s.hole_diameter_m / *s.maiden_hole_diameter_m;
  std::printf(
      "hole %.2f mm, Maiden %.2f mm (ratio %.2f), energy drift %.2e, %zu particles, %zu "
      "steps, %.0f particle-steps/s\n",
      *s.hole_diameter_m * 1e3, *s.maiden_hole_diameter_m * 1e3, ratio, s.energy_error, s.particles,
      s.steps, s.particle_steps_per_s);
  // The hole against Maiden within 30% is SphereImpact.HoleDiameterNearMaiden.
  EXPECT_LT(ratio, 2.0);
  EXPECT_GT(ratio, 0.5);

  // Figure 3 of the paper is Eq. 16 applied to the peak compression at the
  // Table 2 gauges (about 6600 m/s at 1.9 mm, the bulk speed by 8 mm).
  std::map<std::string, const GaugeSummary*> g;
  for (const auto& x : s.gauges) g[x.id] = &x;
  const auto& m = scene.target.material;
  const double bulk = m.bulk_sound_speed_m_s;
  double last = 1e30;
  for (const char* id : {"g1", "g2", "g3", "g4"}) {
    const auto* x = g.at(id);
    ASSERT_TRUE(x->covered) << id;
    const double us = shock_speed_from_compression(m, x->peak_compression);
    std::printf(
        "  %s y %.2f mm: peak p %.3g GPa, mu %.4f (paper %s), Eq. 16 Us %.0f m/s, arrival "
        "%.3g us\n",
        id, x->y_m * 1e3, x->peak_pressure_pa * 1e-9, x->peak_compression,
        std::map<std::string, const char*>{
            {"g1", "0.1641"}, {"g2", "0.01355"}, {"g3", "0.00255"}, {"g4", "0.00089"}}
            .at(id),
        us, x->arrival_s.value_or(-1) * 1e6);
    EXPECT_LT(us, last) << id;  // monotone decay with distance (Table 2)
    last = us;
  }
  const double near = shock_speed_from_compression(m, g.at("g1")->peak_compression);
  const double far = shock_speed_from_compression(m, g.at("g4")->peak_compression);
  EXPECT_GT(near, 1.05 * bulk);        // a shock well above the bulk speed near the spot
  EXPECT_NEAR(far / bulk, 1.0, 0.01);  // the bulk speed by 8 mm
}

// Maiden's law within 30% (issue 4). With Table 1's failure stresses (400 MPa
// target) the hole is 9.22, 9.40 and 9.28 mm at 0.4, 0.3 and 0.2 mm spacing
// at 12 us vs Maiden 6.94 mm (ratio 1.33-1.35) and still growing (15.3 mm at
// the default scene's 45 us): docs/sph-accuracy.md shows why. 400 MPa is a
// static tensile strength, below the hardened flow stress of Al 2024
// (0.38-0.49 GPa at 2-10% plastic strain), so the back-face release fails the
// whole plastic zone and the failed disc (no tension, no shear) flows out with
// its momentum. Not the hole measure, not the artificial viscosity, not the
// post-failure variant. At these strain rates the tensile strength that
// matters is the spall strength, about 1.2-1.5 GPa for 2024 aluminium in
// plate-impact tests (Kanel et al.); the default scene names the lower end.
TEST(SphereImpact, HoleDiameterNearMaidenWithTheSpallStrength) {
  HVI_RELEASE_ONLY("50 s under ASan; the failure model runs there in CoarseSphOnlyPerforates...");
  const auto& spall = coarse_run().s;
  ASSERT_DOUBLE_EQ(coarse_run().scene.target.material.failure_stress_pa, 1.2e9);
  const Scene scene =
      load_scene(std::filesystem::path(HVI_DATA_DIR) / "scenes" / "default.toml",
                 {"physics.far_field=none", "time.end_s=12e-6", "resolution.sph_region_y_m=0.02",
                  "resolution.sph_region_z_m=0.02", "target.failure_stress_pa=400e6"});
  SimulateOptions o;
  o.progress = false;
  const auto paper = simulate(scene, o);
  ASSERT_TRUE(spall.hole_diameter_m && spall.maiden_hole_diameter_m && paper.hole_diameter_m);
  const double ratio = *spall.hole_diameter_m / *spall.maiden_hole_diameter_m;
  const double paper_ratio = *paper.hole_diameter_m / *spall.maiden_hole_diameter_m;
  std::printf(
      "spall strength 1.2 GPa: hole %.2f mm (ratio %.2f); Table 1's 400 MPa: %.2f mm "
      "(ratio %.2f)\n",
      *spall.hole_diameter_m * 1e3, ratio, *paper.hole_diameter_m * 1e3, paper_ratio);
  EXPECT_NEAR(ratio, 1.0, 0.30);  // measured 1.14
  EXPECT_LT(paper.energy_error, 0.01);
  // The weaker plate fails a wider zone: a larger hole, though bounded.
  EXPECT_GT(paper_ratio, ratio);
  EXPECT_LT(paper_ratio, 2.0);  // measured 1.33
}

}  // namespace
