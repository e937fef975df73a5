// Where a coupled run's CPU time goes (tie::Coupled's own clocks, summary.json
// timing_s): the SPH and FE shares of the tie stepper are measured and nested
// inside its total, and an uncoupled run reports as before.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "sim/scene.hpp"
#include "sim/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hvi::sim;

// A cheap tied impact: 2 mm sphere at 3 km/s on a 2 mm plate 16 x 16 mm, a
// 6 x 6 mm SPH spot of 0.5 mm particles in 1 mm bricks, 1 us of it.
Scene tied_scene(const std::vector<std::string>& extra = {}) {
  // One file per process: ctest runs the tests of this file side by side.
  const auto path =
      fs::temp_directory_path() / ("hvi_tie_timing_scene." + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream f(path);
    f << R"(name = "tie-timing"
[projectile]
material = "al1100"
shape = "sphere"
diameter_m = 0.002
velocity_m_s = 3000.0
[target]
material = "al2024"
size_y_m = 0.016
size_z_m = 0.016
thickness_m = 0.002
[impact]
y_m = 0.0
z_m = 0.0
[resolution]
sph_spacing_m = 0.0005
smoothing_ratio = 1.3
sph_region_y_m = 0.006
sph_region_z_m = 0.006
fe_size_m = 0.001
fe_layers = 2
[time]
end_s = 1e-6
cfl = 0.3
gauge_rate_hz = 10e6
snapshot_interval_s = 0.0
[physics]
near_field = "sph"
far_field = "fe"
symmetry_y = false
symmetry_z = false
absorbing_edges = false
[[sensors]]
id = "S1"
y_m = 0.0
z_m = 0.006
)";
  }
  auto scene = load_scene(path, extra);
  fs::remove(path);
  return scene;
}

struct Run {
  SimulationSummary summary;
  nlohmann::json timing;  // summary.json's timing_s
};

Run run(const Scene& scene) {
  const fs::path dir = fs::temp_directory_path() / ("hvi_tie_timing." + std::to_string(::getpid()));
  fs::remove_all(dir);
  SimulateOptions o;
  o.progress = false;
  o.out_dir = dir;
  Run r{simulate(scene, o), {}};
  std::ifstream js(dir / "summary.json");
  r.timing = nlohmann::json::parse(js).at("timing_s");
  fs::remove_all(dir);
  return r;
}

TEST(TieTiming, CoupledRunSplitsItsTimeIntoSphFeAndTie) {
  const auto r = run(tied_scene());
  const auto& t = r.summary.timing;
  ASSERT_EQ(r.summary.solvers, (std::vector<std::string>{"sph", "fe", "tie"}));
  ASSERT_GT(r.summary.steps, 0u);
  ASSERT_TRUE(t.sph.has_value());
  ASSERT_TRUE(t.fe.has_value());
  EXPECT_GT(*t.sph, 0.0);
  EXPECT_GT(*t.fe, 0.0);
  EXPECT_GT(t.tie, 0.0);
  // The stepper's clocks are nested inside simulate's scope around its call:
  // its three parts cannot add up to more than it (the tolerance covers the
  // clock reads themselves).
  const double tol = 1e-3 * t.coupled + 1e-6;
  EXPECT_LE(*t.sph + *t.fe, t.coupled + tol);
  EXPECT_LE(*t.sph + *t.fe + t.tie, t.coupled + tol);
  // And they are all of it but the call itself: nothing of the step is left out.
  EXPECT_GT(*t.sph + *t.fe + t.tie, 0.9 * t.coupled);
  EXPECT_LE(t.coupled, t.total);
  std::printf("tie timing: sph %.3f s, fe %.3f s, tie %.3f s, coupled %.3f s (CPU)\n", *t.sph,
              *t.fe, t.tie, t.coupled);
  // The same in summary.json.
  EXPECT_DOUBLE_EQ(r.timing.at("sph").get<double>(), *t.sph);
  EXPECT_DOUBLE_EQ(r.timing.at("fe").get<double>(), *t.fe);
  EXPECT_DOUBLE_EQ(r.timing.at("tie").get<double>(), t.tie);
  EXPECT_DOUBLE_EQ(r.timing.at("coupled").get<double>(), t.coupled);
}

TEST(TieTiming, UncoupledRunHasNoTieTime) {
  const auto r = run(tied_scene({"physics.far_field=\"none\""}));
  const auto& t = r.summary.timing;
  ASSERT_EQ(r.summary.solvers, std::vector<std::string>{"sph"});
  ASSERT_TRUE(t.sph.has_value());
  ASSERT_TRUE(t.fe.has_value());
  EXPECT_GT(*t.sph, 0.0);
  EXPECT_EQ(*t.fe, 0.0);
  EXPECT_EQ(t.coupled, 0.0);
  EXPECT_EQ(t.tie, 0.0);
  EXPECT_EQ(r.timing.at("fe").get<double>(), 0.0);
  EXPECT_EQ(r.timing.at("tie").get<double>(), 0.0);
}

}  // namespace
