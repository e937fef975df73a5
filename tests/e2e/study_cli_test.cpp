// hvi study end to end: a two-variant grid of the default scene shortened to 1 us, its table,
// figure and fit; a second run that reuses it; --plan on it; a bad --vary; ^C mid-variant.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/e2e/cli_support.hpp"

namespace hvi::test {
namespace {

// stdout of a command (stderr to the test log), and its exit code.
std::pair<int, std::string> capture(const std::string& args) {
  const std::string cmd = std::string(HVI_EXE) + " " + args;
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class StudyCli : public Cli {};

TEST_F(StudyCli, RunsTheGridWritesTableFigureAndFitAndResumes) {
  const fs::path out = dir_ / "s";
  const std::string args = "study " + data("scenes/default.toml") +
                           " --set time.end_s=1e-6 --simulate-only --metric energy_error"
                           " --vary resolution.sph_spacing_m=0.8e-3,0.4e-3"
                           " --vary resolution.fe_size_m=2e-3 --jobs 2 --quiet --out " +
                           out.string();
  const auto [code, stdout_text] = capture(args);
  ASSERT_EQ(code, 0) << stdout_text;
  EXPECT_NE(stdout_text.find("2 variants: 2 run, 0 reused, 0 failed"), std::string::npos)
      << stdout_text;
  const std::string csv = read_text(out / "study.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "variant,resolution.sph_spacing_m,resolution.fe_size_m,error_m,hole_diameter_m,"
            "energy_error,cpu_s,wall_s,particles,elements,steps,status");
  EXPECT_NE(csv.find("\nv000,0.8e-3,2e-3,,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nv001,0.4e-3,2e-3,,"), std::string::npos) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_NE(csv.find(",done\nv001"), std::string::npos) << csv;
  const auto study = nlohmann::json::parse(read_text(out / "study.json"));
  EXPECT_EQ(study["metric"], "energy_error");
  EXPECT_EQ(study["resolution_key"], "resolution.sph_spacing_m");
  ASSERT_EQ(study["groups"].size(), 1u);
  // The energy error falls with the spacing: a positive fitted order.
  EXPECT_GT(study["groups"][0]["order"].get<double>(), 0.5) << study.dump();
  EXPECT_FALSE(cv::imread((out / "study.png").string()).empty());

  // Again: both variants are read back, not run.
  const auto stamp = fs::last_write_time(out / "runs" / "v001" / "summary.json");
  const auto [code2, again] = capture(args);
  EXPECT_EQ(code2, 0);
  EXPECT_NE(again.find("2 variants: 0 run, 2 reused"), std::string::npos) << again;
  EXPECT_EQ(fs::last_write_time(out / "runs" / "v001" / "summary.json"), stamp);
  EXPECT_EQ(read_text(out / "study.csv"), csv);

  // A plan from it.
  const auto [code3, plan] = capture("study --plan " + data("scenes/default.toml") +
                                     " --set time.end_s=1e-6 --metric energy_error --budget 1min"
                                     " --out " +
                                     out.string());
  EXPECT_EQ(code3, 0) << plan;
  EXPECT_NE(plan.find("cost model from 2 runs"), std::string::npos) << plan;

  // A gauge's number as the metric: re-analysed from the finished runs, a column of its own.
  const auto [code4, by_gauge] = capture(
      "study " + data("scenes/default.toml") +
      " --set time.end_s=1e-6 --simulate-only --metric gauges.g1.peak_compression"
      " --vary resolution.sph_spacing_m=0.8e-3,0.4e-3 --vary resolution.fe_size_m=2e-3 --quiet"
      " --out " +
      out.string());
  EXPECT_EQ(code4, 0) << by_gauge;
  EXPECT_NE(by_gauge.find("0 run, 2 reused"), std::string::npos) << by_gauge;
  const std::string csv4 = read_text(out / "study.csv");
  EXPECT_NE(csv4.find(",gauges.g1.peak_compression,cpu_s,"), std::string::npos) << csv4;
  EXPECT_EQ(nlohmann::json::parse(read_text(out / "study.json"))["metric"],
            "gauges.g1.peak_compression");
  const auto pj = nlohmann::json::parse(read_text(out / "plan.json"));
  EXPECT_GE(pj["candidates"].size(), 5u);
  EXPECT_TRUE(pj.contains("chosen")) << pj.dump();
}

TEST_F(StudyCli, RefusesABadGridBeforeRunningAnything) {
  const fs::path out = dir_ / "bad";
  expect_bad_input("study " + data("scenes/default.toml") +
                       " --vary resolution.sph_spacing_m=0.4e-3,-1 --out " + out.string(),
                   "--vary (variant v001: resolution.sph_spacing_m=-1)");
  EXPECT_FALSE(fs::exists(out));
  expect_bad_input("study " + data("scenes/default.toml") + " --vary nokey --out " + out.string(),
                   "--vary: 'nokey': expected KEY=V1,V2,...");
  expect_bad_input("study " + data("scenes/default.toml") + " --out " + out.string(),
                   "a study needs at least one --vary");
  expect_bad_input(
      "study --plan " + data("scenes/default.toml") + " --budget 3fortnights --out " + out.string(),
      "--budget");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(StudyCli, InterruptStopsTheRunningVariantAndKeepsTheTable) {
  const fs::path out = dir_ / "int";
  std::vector<std::string> args{HVI_EXE,
                                "study",
                                data("scenes/default.toml"),
                                "--set",
                                "time.end_s=20e-6",
                                "--set",
                                "time.snapshot_interval_s=2e-6",
                                "--set",
                                "resolution.fe_size_m=2e-3",
                                "--simulate-only",
                                "--metric",
                                "energy_error",
                                "--vary",
                                "resolution.sph_spacing_m=0.8e-3",
                                "--quiet",
                                "--threads",
                                "1",
                                "--out",
                                out.string()};
  // Once the variant's second snapshot is out it is under way and far from its end: ^C.
  EXPECT_EQ(interrupt_when(args, out / "runs" / "v000" / "snapshots" / "particles_00001.h5"), 130);
  const std::string csv = read_text(out / "study.csv");
  EXPECT_NE(csv.find("\nv000,0.8e-3,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",interrupted\n"), std::string::npos) << csv;
  // The child wrote its partial results and says so; the variant is not taken as done.
  const auto summary = nlohmann::json::parse(read_text(out / "runs" / "v000" / "summary.json"));
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  const auto marker = nlohmann::json::parse(read_text(out / "runs" / "v000" / "variant.json"));
  EXPECT_EQ(marker["status"], "interrupted");

  // Run again: the variant goes on from its checkpoint instead of starting over.
  std::string again_args;
  for (std::size_t k = 1; k < args.size(); ++k) again_args += " " + args[k];
  const auto [code, text] = capture(again_args);
  EXPECT_EQ(code, 0) << text;
  EXPECT_NE(text.find("1 variant: 1 run, 0 reused, 0 failed"), std::string::npos) << text;
  const auto done = nlohmann::json::parse(read_text(out / "runs" / "v000" / "summary.json"));
  EXPECT_FALSE(done["interrupted"].get<bool>());
  EXPECT_EQ(done["restarted_from"], (out / "runs" / "v000" / "checkpoint.h5").string());
  EXPECT_EQ(done["end_time_s"].get<double>(), 20e-6);
}

}  // namespace
}  // namespace hvi::test
