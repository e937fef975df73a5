// The work estimate (sim/work.hpp): the bundled scenes pass with room to
// spare, the default scene's estimate is near what it takes (summary.json of
// `hvi run data/scenes/default.toml`: 2057 particles in the symmetric quarter,
// 159856 elements in the quarter; sub-cycled, 4519 SPH steps in 1413 FE steps,
// single-rate 4267 of each), and runaway scenes are refused by the key that
// drives them, before anything is allocated.
#include "sim/work.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/error.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hvi::sim;

std::string scene_path(const std::string& name) {
  return (fs::path(HVI_DATA_DIR) / "scenes" / (name + ".toml")).string();
}

TEST(Work, BundledScenesAreWellInsideTheBounds) {
  for (const auto& entry : fs::directory_iterator(fs::path(HVI_DATA_DIR) / "scenes")) {
    const Scene s = load_scene(entry.path());
    EXPECT_NO_THROW(check_work(s, entry.path().string())) << entry.path();
    const WorkEstimate w = estimate_work(s);
    // normal.toml and oblique.toml, the paper's scenes, are the heaviest: 3.1e9.
    EXPECT_LT(w.particle_steps(), 0.2 * WorkBounds{}.particle_steps) << entry.path();
    EXPECT_LT(w.element_steps(), 0.1 * WorkBounds{}.element_steps) << entry.path();
  }
}

TEST(Work, TheDefaultSceneEstimateIsNearItsRun) {
  const WorkEstimate w = estimate_work(load_scene(scene_path("default")));
  // No symmetry credit: four quarters.
  EXPECT_GT(w.particles, 4 * 2057 * 0.8);
  EXPECT_LT(w.particles, 4 * 2057 * 1.25);
  EXPECT_NEAR(w.elements, 4 * 159856, 0.25 * 4 * 159856);
  EXPECT_GT(w.sph_steps, 4519 / 2.0);
  EXPECT_LT(w.sph_steps, 4519 * 2.0);
  EXPECT_GT(w.fe_steps, 1413 / 2.0);
  EXPECT_LT(w.fe_steps, 1413 * 2.0);
  EXPECT_EQ(w.steps, w.fe_steps);  // the FE's step drives
  EXPECT_DOUBLE_EQ(w.element_steps(), w.elements * w.fe_steps);
  const WorkEstimate single =
      estimate_work(load_scene(scene_path("default"), {"time.fe_subcycling=false"}));
  EXPECT_GT(single.fe_steps, 4267 / 2.0);
  EXPECT_LT(single.fe_steps, 4267 * 2.0);
  EXPECT_EQ(single.sph_steps, single.fe_steps);
}

void expect_refused(const std::string& override_, const std::string& key) {
  const Scene s = load_scene(scene_path("default"), {override_});
  try {
    check_work(s, "default.toml");
    ADD_FAILURE() << override_ << " was not refused";
  } catch (const hvi::InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("default.toml: " + key + ": the scene needs about", 0), 0u) << m;
    EXPECT_NE(m.find("--force"), std::string::npos) << m;
  }
}

TEST(Work, RunawayScenesAreRefusedByTheKeyThatDrivesThem) {
  expect_refused("resolution.sph_spacing_m=1e-7", "resolution.sph_spacing_m");
  expect_refused("projectile.diameter_m=0.5", "projectile.diameter_m");
  expect_refused("resolution.fe_size_m=2e-5", "resolution.fe_size_m");
  expect_refused("time.end_s=1", "resolution.sph_spacing_m");
}

}  // namespace
