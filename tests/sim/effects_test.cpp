// summary.json's "effects" come from what the built solvers report
// (RunModel::effects), not from the scene; for every bundled scene the two
// must still agree word for word and in order, or a summary would change.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/effects.hpp"
#include "sim/run_model.hpp"
#include "sim/scene.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hvi::sim;

TEST(Effects, SolversReportWhatEveryBundledSceneNames) {
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(HVI_DATA_DIR) / "scenes")) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().filename().string());
    // Built, not stepped: the reports are the solvers' configuration.
    const Scene scene = load_scene(entry.path());
    const RunModel model(scene, 1);
    EXPECT_EQ(model.effects(), effects(scene));
    ++scenes;
  }
  EXPECT_GE(scenes, 5);
}

TEST(Effects, MergeKeepsOneOrderAndEachWordOnce) {
  EXPECT_EQ(merge_effects({{"sph", "symmetry_y", "thermal_softening", "principal_stress_failure"},
                           {"fe", "symmetry_y"},
                           {"sph_fe_tie"}}),
            (std::vector<std::string>{"sph", "fe", "sph_fe_tie", "principal_stress_failure",
                                      "thermal_softening", "symmetry_y"}));
  // A word outside the vocabulary is kept, after the known ones.
  EXPECT_EQ(merge_effects({{"new_effect", "fe"}}), (std::vector<std::string>{"fe", "new_effect"}));
}

}  // namespace
