// A projectile the particle spacing cannot resolve is simulated, but never
// silently: below two spacings, or with a lattice mass more than 10 % off the
// sphere's, the summary carries a warning with the modelled mass.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/scene.hpp"
#include "sim/simulate.hpp"

namespace {

hvi::sim::SimulationSummary first_steps(const std::string& diameter_m) {
  const auto scene = hvi::sim::load_scene(
      std::filesystem::path(HVI_DATA_DIR) / "scenes" / "default.toml",
      {"projectile.diameter_m=" + diameter_m, "time.end_s=2e-7", "physics.far_field=\"none\""});
  hvi::sim::SimulateOptions o;
  o.progress = false;
  o.threads = 1;
  return hvi::sim::simulate(scene, o);
}

TEST(ProjectileResolution, AnUnresolvedProjectileIsAWarningWithItsMass) {
  const auto tiny = first_steps("1e-4");  // a quarter of the 0.4 mm spacing
  ASSERT_EQ(tiny.warnings.size(), 1u);
  EXPECT_NE(tiny.warnings[0].find("spans 0.25 particle spacings"), std::string::npos)
      << tiny.warnings[0];
  EXPECT_NE(tiny.warnings[0].find("489 x the sphere's"), std::string::npos) << tiny.warnings[0];
  EXPECT_EQ(tiny.to_json()["warnings"].size(), 1u);
  // The default 3 mm sphere (7.5 spacings) is resolved: no warning.
  EXPECT_TRUE(first_steps("0.003").warnings.empty());
}

}  // namespace
