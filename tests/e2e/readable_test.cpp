// Results people can read: the record section, captions that say what is
// missing, provenance in every JSON, the command's habits (version, typos,
// materials).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/e2e/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using hvi::test::Cli;
using hvi::test::data;
using hvi::test::Result;
using hvi::test::run;

nlohmann::json json_of(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// stdout of the command (run() keeps only stderr).
std::string output_of(const std::string& args, const fs::path& scratch) {
  const fs::path out = scratch / "stdout.txt";
  const std::string cmd = std::string(HVI_EXE) + " " + args + " >" + out.string() + " 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << args;
  std::ifstream in(out);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST_F(Cli, AnalyzeDrawsARecordSectionAndSaysWhenCurvesAreMissing) {
  const std::string traces = data("traces/example/traces.csv");
  const fs::path bare = dir_ / "bare", full = dir_ / "full";
  ASSERT_EQ(run("analyze " + traces + " --no-scalograms --out " + bare.string()).code, 0);
  const auto j = json_of(bare / "analysis.json");
  EXPECT_EQ(j["images"]["waveforms"], "waveforms.png");
  EXPECT_NE(j["dispersion_curves"].get<std::string>().find("--material"), std::string::npos);
  const cv::Mat section = cv::imread((bare / "waveforms.png").string());
  ASSERT_FALSE(section.empty());
  EXPECT_GE(section.cols, 1000);

  ASSERT_EQ(run("analyze " + traces +
                " --material al2024 --thickness 0.002 --no-scalograms --out " + full.string())
                .code,
            0);
  EXPECT_NE(
      json_of(full / "analysis.json")["dispersion_curves"].get<std::string>().find("--source"),
      std::string::npos);
  ASSERT_EQ(run("analyze " + traces +
                " --material al2024 --thickness 0.002 --source 0.012,0.025 --no-scalograms "
                "--log-amplitude --out " +
                full.string())
                .code,
            0);
  EXPECT_EQ(json_of(full / "analysis.json")["dispersion_curves"], "drawn");
  // The record section with the arrival lines differs from the one without.
  const cv::Mat with_lines = cv::imread((full / "waveforms.png").string());
  ASSERT_EQ(with_lines.size(), section.size());
  EXPECT_GT(cv::norm(with_lines, section, cv::NORM_L1), 0.0);
}

TEST_F(Cli, MeasuredRecordsAreInVolts) {
  const fs::path out = dir_ / "v";
  ASSERT_EQ(run("analyze " + data("recordings/vallen-steel-plate/sample.tradb") +
                " --no-scalograms --out " + out.string())
                .code,
            0);
  EXPECT_EQ(json_of(out / "analysis.json")["unit"], "V");
  EXPECT_TRUE(fs::exists(out / "waveforms.png"));
}

TEST_F(Cli, JsonOutputsRecordVersionCommandLineAndTheSceneAsRun) {
  const fs::path out = dir_ / "sim";
  ASSERT_EQ(run("simulate " + data("scenes/default.toml") +
                " --set time.end_s=1e-6 --set projectile.velocity_m_s=3000 --out " + out.string())
                .code,
            0);
  const auto j = json_of(out / "summary.json");
  EXPECT_EQ(j["hvi_version"].get<std::string>().rfind("0.1.0", 0), 0u) << j["hvi_version"];
  const std::string line = j["command_line"];
  EXPECT_NE(line.find("simulate"), std::string::npos) << line;
  EXPECT_NE(line.find("--set time.end_s=1e-6"), std::string::npos) << line;
  EXPECT_EQ(j["overrides"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["scene_as_run"]["time"]["end_s"].get<double>(), 1e-6);
  EXPECT_DOUBLE_EQ(j["scene_as_run"]["projectile"]["velocity_m_s"].get<double>(), 3000.0);
  // The scene file's other keys are there too.
  EXPECT_TRUE(j["scene_as_run"]["target"].contains("thickness_m"));

  const fs::path loc = dir_ / "loc";
  ASSERT_EQ(run("locate --sensors " + data("arrivals/sensors.csv") + " --arrivals " +
                data("arrivals/example.csv") + " --speed 5585 --out " + loc.string())
                .code,
            0);
  EXPECT_NE(json_of(loc / "location.json")["command_line"].get<std::string>().find("locate"),
            std::string::npos);
  EXPECT_EQ(output_of("--version", dir_).rfind("hvi 0.1.0", 0), 0u);
}

TEST_F(Cli, LocateFromTracesDrawsWhatItPicked) {
  const fs::path out = dir_ / "loc";
  ASSERT_EQ(run("locate --sensors " + data("traces/example/sensors.csv") + " --traces " +
                data("traces/example/traces.csv") + " --speed 5585 --out " + out.string())
                .code,
            0);
  EXPECT_EQ(json_of(out / "location.json")["images"]["waveforms"], "waveforms.png");
  const cv::Mat section = cv::imread((out / "waveforms.png").string());
  ASSERT_FALSE(section.empty());
  // From arrivals there is no record to draw.
  const fs::path plain = dir_ / "plain";
  ASSERT_EQ(run("locate --sensors " + data("arrivals/sensors.csv") + " --arrivals " +
                data("arrivals/example.csv") + " --speed 5585 --out " + plain.string())
                .code,
            0);
  EXPECT_FALSE(fs::exists(plain / "waveforms.png"));
}

TEST_F(Cli, UnknownCommandNamesTheNearest) {
  expect_bad_input("lcoate --help", "did you mean 'locate'");
  expect_bad_input("frobnicate", "unknown command 'frobnicate'");
}

TEST_F(Cli, UserMaterialsJoinTheBuiltInOnes) {
  const fs::path mats = dir_ / "mats";
  fs::create_directories(mats);
  {
    std::ifstream in(data("materials/al2024.toml"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("name = \"al2024\""), 15, "name = \"myal\"");
    std::ofstream(mats / "myal.toml") << text;
  }
  const std::string c = (dir_ / "c.csv").string();
  expect_bad_input("dispersion --material myal --thickness 0.002 --fmax 1e6 --out " + c, "myal");
  EXPECT_EQ(run("dispersion --material myal --thickness 0.002 --fmax 1e6 --out " + c +
                " --materials " + mats.string())
                .code,
            0);
  const std::string list = output_of("--materials " + mats.string() + " materials", dir_);
  EXPECT_NE(list.find("myal,2785,"), std::string::npos) << list;
  EXPECT_NE(list.find("al2024,2785,"), std::string::npos) << list;
  EXPECT_NE(list.find("Table 1"), std::string::npos) << list;
  expect_bad_input("--materials " + (dir_ / "none").string() + " materials", "not a directory");
}

}  // namespace
