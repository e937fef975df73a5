// SimulateOptions::write_summary: `hvi run` extends the summary and writes
// summary.json once itself; simulate() then writes every other file but not it.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sim/scene.hpp"
#include "sim/simulate.hpp"
#include "sim/sph/solver.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hvi::sim;

void run_into(const fs::path& dir, bool write_summary) {
  const Scene scene = load_scene(fs::path(HVI_DATA_DIR) / "scenes" / "flyer-plate.toml",
                                 {"time.end_s=2e-7", "time.snapshot_interval_s=0"});
  SimulateOptions o;
  o.out_dir = dir;
  o.progress = false;
  o.threads = 1;
  o.write_summary = write_summary;
  (void)simulate(scene, o);
}

TEST(SimulateSummary, WrittenOnlyWhenAskedFor) {
  const fs::path base =
      fs::temp_directory_path() /
      ("hvi_simulate_summary_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(base);
  run_into(base / "own", true);
  EXPECT_TRUE(fs::exists(base / "own" / "summary.json"));
  run_into(base / "caller", false);
  EXPECT_FALSE(fs::exists(base / "caller" / "summary.json"));
  EXPECT_TRUE(fs::exists(base / "caller" / "gauges.h5"));
  EXPECT_TRUE(fs::exists(base / "caller" / "traces.csv"));
  fs::remove_all(base);
}

// The machine the timings come from: the CPU as Linux names it, and the SPH clone it ran.
TEST(SimulateSummary, SaysWhichCpuAndSimdTheTimingsComeFrom) {
  const fs::path dir =
      fs::temp_directory_path() /
      ("hvi_simulate_machine_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(dir);
  run_into(dir, true);
  std::ifstream in(dir / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  const auto j = nlohmann::json::parse(text.str());
  ASSERT_TRUE(j.contains("cpu"));
  const std::string cpu = j["cpu"];
  EXPECT_FALSE(cpu.empty());
  EXPECT_EQ(j["sph_simd"], hvi::sim::sph::simd_clone());
  EXPECT_TRUE(j["sph_simd"] == "avx512" || j["sph_simd"] == "avx2" || j["sph_simd"] == "baseline");
  std::ifstream info("/proc/cpuinfo");
  if (info) {
    EXPECT_NE(cpu, "unknown") << "Linux gives a model name";
  }
  fs::remove_all(dir);
}

// Sub-cycled, the SPH steps several times per FE step: each throughput counts its own
// solver's steps over the same loop time.
TEST(SimulateSummary, ThroughputsCountEachSolversOwnSteps) {
  const Scene scene =
      load_scene(fs::path(HVI_DATA_DIR) / "scenes" / "default.toml",
                 {"resolution.sph_spacing_m=0.8e-3", "resolution.fe_size_m=2e-3", "time.end_s=1e-6",
                  "time.snapshot_interval_s=0", "time.fe_subcycling=true"});
  SimulateOptions o;
  o.out_dir =
      fs::temp_directory_path() /
      ("hvi_simulate_rates_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  o.progress = false;
  o.threads = 1;
  const SimulationSummary s = simulate(scene, o);
  fs::remove_all(o.out_dir);
  ASSERT_GT(s.sph_steps, s.fe_steps) << "the scene must sub-cycle";
  ASSERT_GT(s.element_steps_per_s, 0.0);
  const double expected =
      static_cast<double>(s.particles * s.sph_steps) / static_cast<double>(s.elements * s.fe_steps);
  EXPECT_NEAR(s.particle_steps_per_s / s.element_steps_per_s, expected, 1e-12 * expected);
}

}  // namespace
