// Checkpoint and restart (sim/checkpoint.hpp): a run stopped after N steps and restarted from
// its checkpoint writes the same gauges, traces, snapshots and summary, bit for bit, as the run
// never stopped (the timing figures and the provenance aside), for the coupled SPH-FE scene, an
// SPH-only flyer plate and an FE-only plate. A checkpoint of another scene, a corrupt one or
// one of too many gauge samples is bad input.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/h5.hpp"
#include "sim/checkpoint.hpp"
#include "sim/scene.hpp"
#include "sim/simulate.hpp"
#include "tests/summary_without_timing.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hvi::sim;

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

nlohmann::json summary_without_timing(const fs::path& dir) {
  return hvi::test::summary_without_timing(nlohmann::json::parse(bytes(dir / "summary.json")));
}

class Checkpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() /
            ("hvi_checkpoint_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(base_);
  }
  void TearDown() override { fs::remove_all(base_); }

  SimulationSummary run(const Scene& scene, const fs::path& dir, std::size_t stop_after = 0,
                        const fs::path& restart = {}, double checkpoint_interval_s = 0.0) {
    SimulateOptions o;
    o.checkpoint_interval_s = checkpoint_interval_s;
    o.out_dir = dir;
    o.progress = false;
    o.threads = 1;
    o.stop_after_steps = stop_after;
    o.restart = restart;
    return simulate(scene, o);
  }

  // Whole, stopped after `stop` steps then restarted: the same files.
  void expect_restart_identical(const std::string& deck, const std::vector<std::string>& sets,
                                std::size_t stop) {
    const Scene scene = load_scene(fs::path(HVI_DATA_DIR) / "scenes" / deck, sets);
    const auto whole = run(scene, base_ / "whole");
    ASSERT_GT(whole.steps, stop + 5) << "the run must go on after the stop";
    const auto part = run(scene, base_ / "parts", stop);
    ASSERT_TRUE(part.interrupted);
    EXPECT_EQ(part.steps, stop);
    EXPECT_EQ(part.checkpoint, kCheckpointFile);
    ASSERT_TRUE(fs::exists(base_ / "parts" / kCheckpointFile));
    const auto rest = run(scene, base_ / "parts", 0, base_ / "parts" / kCheckpointFile);
    EXPECT_FALSE(rest.interrupted);
    EXPECT_EQ(rest.steps, whole.steps);
    EXPECT_EQ(rest.restarted_from, (base_ / "parts" / kCheckpointFile).string());
    for (const char* f : {"gauges.h5", "traces.csv", "sensors.csv"})
      EXPECT_EQ(bytes(base_ / "whole" / f), bytes(base_ / "parts" / f)) << deck << ": " << f;
    for (const auto& e : fs::recursive_directory_iterator(base_ / "whole")) {
      if (!e.is_regular_file() || e.path().filename() == "summary.json") continue;
      const auto rel = fs::relative(e.path(), base_ / "whole");
      EXPECT_EQ(bytes(e.path()), bytes(base_ / "parts" / rel)) << deck << ": " << rel;
    }
    EXPECT_EQ(summary_without_timing(base_ / "whole"), summary_without_timing(base_ / "parts"))
        << deck;
  }

  fs::path base_;
};

TEST_F(Checkpoint, CoupledSphFeRestartIsBitIdentical) {
  expect_restart_identical("default.toml",
                           {"resolution.sph_spacing_m=0.8e-3", "resolution.fe_size_m=2e-3",
                            "time.end_s=1.2e-6", "time.snapshot_interval_s=0.4e-6"},
                           25);
}

TEST_F(Checkpoint, SubcycledCoupledRestartIsBitIdentical) {
  expect_restart_identical(
      "default.toml",
      {"resolution.sph_spacing_m=0.8e-3", "resolution.fe_size_m=2e-3", "time.end_s=3e-6",
       "time.snapshot_interval_s=1e-6", "time.fe_subcycling=true"},
      12);
}

TEST_F(Checkpoint, SphOnlyFlyerPlateRestartIsBitIdentical) {
  expect_restart_identical("flyer-plate.toml",
                           {"time.end_s=0.12e-6", "time.snapshot_interval_s=0.05e-6"}, 20);
}

// The switch's per-particle scale is state (sph/viscosity_scale): without it in the
// checkpoint the restarted run would start from alpha_min everywhere.
TEST_F(Checkpoint, SphWithTheViscositySwitchRestartIsBitIdentical) {
  expect_restart_identical(
      "flyer-plate.toml",
      {"time.end_s=0.12e-6", "time.snapshot_interval_s=0.05e-6",
       "physics.viscosity_switch=\"morris_monaghan\"", "physics.viscosity_alpha=2"},
      20);
}

// --checkpoint-interval-s: a checkpoint falls due at every step here. Writing them changes no
// output, the run is not interrupted, and the last one (taken before the last step) restarts
// to the same files.
TEST_F(Checkpoint, IntervalCheckpointsChangeNothingAndTheLastOneRestarts) {
  const Scene scene =
      load_scene(fs::path(HVI_DATA_DIR) / "scenes" / "flyer-plate.toml", {"time.end_s=0.06e-6"});
  const auto plain = run(scene, base_ / "plain");
  const auto with = run(scene, base_ / "with", 0, {}, 1e-9);
  EXPECT_FALSE(with.interrupted);
  EXPECT_EQ(with.checkpoint, kCheckpointFile);
  ASSERT_TRUE(fs::exists(base_ / "with" / kCheckpointFile));
  for (const char* f : {"gauges.h5", "traces.csv"})
    EXPECT_EQ(bytes(base_ / "plain" / f), bytes(base_ / "with" / f)) << f;
  const auto again = run(scene, base_ / "with", 0, base_ / "with" / kCheckpointFile);
  EXPECT_EQ(again.steps, plain.steps);
  EXPECT_EQ(bytes(base_ / "plain" / "gauges.h5"), bytes(base_ / "with" / "gauges.h5"));
  EXPECT_EQ(summary_without_timing(base_ / "plain"), summary_without_timing(base_ / "with"));
}

TEST_F(Checkpoint, FeOnlyPlateRestartIsBitIdentical) {
  expect_restart_identical(
      "pencil-lead-break.toml",
      {"resolution.fe_size_m=2e-3", "time.end_s=3e-6", "time.snapshot_interval_s=1e-6"}, 10);
}

TEST_F(Checkpoint, AnotherSceneACorruptFileOrTooShortARunIsBadInput) {
  const auto deck = fs::path(HVI_DATA_DIR) / "scenes" / "flyer-plate.toml";
  const Scene scene = load_scene(deck, {"time.end_s=0.1e-6", "time.snapshot_interval_s=0"});
  const auto stopped = run(scene, base_ / "a", 40);
  ASSERT_GT(stopped.time_s.size(), 3u);
  const fs::path ckpt = base_ / "a" / kCheckpointFile;
  // Another projectile speed.
  const Scene faster = load_scene(
      deck, {"time.end_s=0.1e-6", "time.snapshot_interval_s=0", "projectile.velocity_m_s=5000"});
  try {
    run(faster, base_ / "a", 0, ckpt);
    FAIL() << "restarted another scene";
  } catch (const hvi::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("projectile.velocity_m_s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(ckpt.string()), std::string::npos) << e.what();
  }
  // A later end is a continuation; an end before the checkpoint's samples is not.
  const Scene shorter = load_scene(deck, {"time.end_s=0.01e-6", "time.snapshot_interval_s=0"});
  EXPECT_THROW(run(shorter, base_ / "a", 0, ckpt), hvi::InputError);
  // Truncated, and not HDF5 at all.
  const std::string whole = bytes(ckpt);
  std::ofstream(base_ / "cut.h5", std::ios::binary) << whole.substr(0, whole.size() / 2);
  EXPECT_THROW(run(scene, base_ / "b", 0, base_ / "cut.h5"), hvi::InputError);
  std::ofstream(base_ / "text.h5") << "not a checkpoint\n";
  EXPECT_THROW(run(scene, base_ / "b", 0, base_ / "text.h5"), hvi::InputError);
  // An HDF5 archive of the wrong kind, and one with a particle array of another length.
  hvi::io::Archive other;
  other.put("sph/x", std::vector<double>{1.0, 2.0});
  hvi::io::write_archive_h5(base_ / "other.h5", other);
  EXPECT_THROW(run(scene, base_ / "b", 0, base_ / "other.h5"), hvi::InputError);
  auto archive = hvi::io::read_archive_h5(ckpt);
  archive.values["sph/x"].pop_back();
  hvi::io::write_archive_h5(base_ / "short.h5", archive);
  try {
    run(scene, base_ / "b", 0, base_ / "short.h5");
    FAIL() << "restarted a checkpoint with a short particle array";
  } catch (const hvi::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'sph/x'"), std::string::npos) << e.what();
  }
  // A particle's energy-floor account that no run can have: a negative or fractional count.
  for (const double count : {-1.0, 0.5}) {
    auto bad = hvi::io::read_archive_h5(ckpt);
    bad.values["sph/floor_events"][0] = count;
    hvi::io::write_archive_h5(base_ / "floor.h5", bad);
    try {
      run(scene, base_ / "b", 0, base_ / "floor.h5");
      FAIL() << "restarted a checkpoint with a floor count of " << count;
    } catch (const hvi::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("'sph/floor_events'"), std::string::npos) << e.what();
    }
  }
}

TEST(CheckpointArchive, RoundTripsValuesAndTextsExactly) {
  const fs::path p = fs::temp_directory_path() / "hvi_checkpoint_archive_test.h5";
  hvi::io::Archive a;
  a.put("sph/x", std::vector<double>{0.1, -2.5e-300, 1.0 / 3.0});
  a.put("fe/t", 4.2e-6);
  a.put("empty", std::vector<double>{});
  a.texts["scene_as_run"] = "{\"a\": 1}\n\x01\xff";
  hvi::io::write_archive_h5(p, a);
  const auto b = hvi::io::read_archive_h5(p);
  EXPECT_EQ(b.values, a.values);
  EXPECT_EQ(b.texts, a.texts);
  EXPECT_EQ(b.where, p.string());
  EXPECT_THROW((void)b.get("sph/x", 4), hvi::InputError);
  EXPECT_THROW((void)b.get("missing", 1), hvi::InputError);
  EXPECT_THROW((void)b.count("sph/x"), hvi::InputError);
  fs::remove(p);
}

}  // namespace
