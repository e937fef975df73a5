// ^C and --restart through the command: `hvi run` stopped by SIGINT mid-simulation exits 130
// with a checkpoint, `--restart` finishes it, and the outputs match an uninterrupted run's
// (summary.json but for timing and provenance, gauges.h5 byte for byte, the location).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/e2e/cli_support.hpp"
#include "tests/summary_without_timing.hpp"

namespace hvi::test {
namespace {

nlohmann::json comparable(const fs::path& dir) {
  return summary_without_timing(nlohmann::json::parse(slurp(dir / "summary.json")));
}

class RestartCli : public Cli {};

TEST_F(RestartCli, InterruptedRunRestartsToTheSameResults) {
  const std::string scene = data("scenes/default.toml");
  const std::string sets =
      " --set resolution.sph_spacing_m=0.8e-3 --set resolution.fe_size_m=2e-3"
      " --set time.end_s=20e-6 --set time.snapshot_interval_s=2e-6 --threads 1 --no-scalograms"
      " --quiet";
  const fs::path whole = dir_ / "whole", parts = dir_ / "parts";
  ASSERT_EQ(run("run " + scene + sets + " --out " + whole.string()).code, 0);

  std::vector<std::string> args{HVI_EXE, "run", scene};
  std::istringstream words(sets);
  for (std::string w; words >> w;) args.push_back(w);
  args.insert(args.end(), {"--out", parts.string()});
  // Once the second snapshot is out the run is under way and far from its end.
  ASSERT_EQ(interrupt_when(args, parts / "snapshots" / "particles_00001.h5"), 130);
  const auto stopped = nlohmann::json::parse(slurp(parts / "summary.json"));
  ASSERT_TRUE(stopped["interrupted"].get<bool>());
  EXPECT_EQ(stopped["checkpoint"], "checkpoint.h5");
  EXPECT_LT(stopped["end_time_s"].get<double>(), 20e-6);

  const Result r = run("run " + scene + sets + " --out " + parts.string() + " --restart " +
                       (parts / "checkpoint.h5").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(whole / "gauges.h5"), slurp(parts / "gauges.h5"));
  EXPECT_EQ(slurp(whole / "arrivals.csv"), slurp(parts / "arrivals.csv"));
  EXPECT_EQ(comparable(whole), comparable(parts));
  EXPECT_FALSE(fs::exists(parts / "checkpoint.h5")) << "a finished run's checkpoint is stale";

  // Another scene is refused with the key that differs.
  expect_bad_input("run " + scene + sets + " --set projectile.angle_deg=10 --out " +
                       (dir_ / "other").string() + " --restart " +
                       (whole / "summary.json").string(),
                   "summary.json");
}

}  // namespace
}  // namespace hvi::test
