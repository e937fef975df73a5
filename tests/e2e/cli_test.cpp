// The hvi command as other programs call it: exit codes, one-line errors, and
// the files of DESIGN.md.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/e2e/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using hvi::test::Cli;
using hvi::test::data;
using hvi::test::Result;
using hvi::test::run;

TEST_F(Cli, DispersionAcceptance) {
  const std::string out = (dir_ / "c.csv").string();
  ASSERT_EQ(run("dispersion --material al2024 --thickness 0.002 --fmax 2e6 --out " + out).code, 0);
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "f_hz,mode,phase_m_s,group_m_s");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A2 starts at 2.40 MHz (f d = 4.8 MHz mm): below 2 MHz it does not exist.
  for (const char* mode : {",S0,", ",S1,", ",S2,", ",A0,", ",A1,"})
    EXPECT_NE(text.find(mode), std::string::npos) << mode;
  EXPECT_EQ(text.find(",A2,"), std::string::npos);
  ASSERT_EQ(run("dispersion --cl 6531 --ct 3205 --thickness 0.002 --fmax 3e6 --out " + out).code,
            0);
  std::ifstream again(out);
  const std::string wide((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
  EXPECT_NE(wide.find(",A2,"), std::string::npos);
  expect_bad_input("dispersion --material nosuch --thickness 0.002 --out " + out, "nosuch");
  expect_bad_input("dispersion --material al2024 --thickness -1 --out " + out, "thickness");
}

TEST_F(Cli, PickAndAnalyzeAcceptance) {
  const std::string traces = data("traces/example/traces.csv");
  ASSERT_TRUE(fs::exists(traces));
  const std::string arrivals = (dir_ / "a.csv").string();
  ASSERT_EQ(run("pick " + traces + " --method aic --out " + arrivals).code, 0);
  std::ifstream in(arrivals);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "id,arrival_s,quality");
  const fs::path an = dir_ / "an";
  ASSERT_EQ(
      run("analyze " + traces + " --material al2024 --thickness 0.002 --out " + an.string()).code,
      0);
  std::ifstream jf(an / "analysis.json");
  const auto j = nlohmann::json::parse(jf);
  ASSERT_TRUE(j.contains("traces"));
  ASSERT_FALSE(j["traces"].empty());
  for (const auto& t : j["traces"]) {
    for (const char* key : {"id", "arrival_s", "peak_frequency_hz", "energy_fraction_below_1mhz"})
      EXPECT_TRUE(t.contains(key)) << key;
    if (t.contains("S0")) {
      EXPECT_TRUE(t.contains("A0"));
      EXPECT_TRUE(t["S0"].contains("peak_frequency_hz"));
      EXPECT_TRUE(t["A0"].contains("energy_fraction_below_1mhz"));
    }
    for (const auto& [key, image] : t["images"].items())
      EXPECT_TRUE(fs::exists(an / image.get<std::string>())) << image;
  }
}

TEST_F(Cli, BadTraceFilesExit2WithOneLine) {
  const std::string out = (dir_ / "a.csv").string();
  expect_bad_input("pick " + write("empty.csv", "") + " --out " + out, "empty.csv: empty file");
  expect_bad_input("pick " + write("hdr.csv", "t,a\n0,1\n") + " --out " + out, "hdr.csv:1");
  expect_bad_input("pick " + write("rag.csv", "time_s,a,b\n0,1,2\n1e-7,1\n") + " --out " + out,
                   "rag.csv:3");
  expect_bad_input("pick " + write("txt.csv", "time_s,a\n0,1\n1e-7,abc\n") + " --out " + out,
                   "txt.csv:3");
  expect_bad_input("pick " + write("nan.csv", "time_s,a\n0,nan\n1e-7,1\n") + " --out " + out,
                   "nan.csv:2");
  expect_bad_input("pick " + write("inf.csv", "time_s,a\n0,1\n1e-7,inf\n") + " --out " + out,
                   "inf.csv:3");
  expect_bad_input(
      "pick " + write("nonu.csv", "time_s,a\n0,1\n1e-7,1\n2e-7,1\n5e-7,1\n") + " --out " + out,
      "nonu.csv:5: non-uniform sampling");
  expect_bad_input("pick " + write("dup.csv", "time_s,a,a\n0,1,1\n1e-7,1,1\n") + " --out " + out,
                   "duplicate trace id");
  expect_bad_input("pick " + (dir_ / "missing.csv").string() + " --out " + out, "cannot open");
  expect_bad_input("pick " + data("traces/example/traces.csv") + " --method magic --out " + out,
                   "magic");
  expect_bad_input("pick " + write("m1.csv", "time_s,a\n0,1\n1e-6,2\n2e-6,1\n") + " " +
                       write("m2.csv", "time_s,b\n0,1\n5e-7,2\n1e-6,1\n") + " --out " + out,
                   "m2.csv: sampling rate 2e+06 Hz differs");
  EXPECT_FALSE(fs::exists(out)) << "no output on bad input";
}

TEST_F(Cli, UnknownOptionIsBadInput) {
  const Result r = run("dispersion --colour red");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("hvi: error: ", 0), 0u) << r.err;
}

TEST_F(Cli, LocateAcceptance) {
  const fs::path loc = dir_ / "loc";
  ASSERT_EQ(run("locate --sensors " + data("arrivals/sensors.csv") + " --arrivals " +
                data("arrivals/example.csv") + " --speed 5300 --out " + loc.string())
                .code,
            0);
  std::ifstream jf(loc / "location.json");
  const auto j = nlohmann::json::parse(jf);
  for (const char* key : {"y_m", "z_m", "sigma_y_m", "sigma_z_m", "speed_m_s", "rms_residual_s",
                          "sensors_used", "sensors_rejected", "image_peak"})
    EXPECT_TRUE(j.contains(key)) << key;
  // data/arrivals/README.md: the true spot is (25, 40) mm, arrival noise 0.1 us.
  EXPECT_LT(std::hypot(j["y_m"].get<double>() - 0.025, j["z_m"].get<double>() - 0.040), 3e-3);
  EXPECT_TRUE(fs::exists(loc / "image.png"));

  const fs::path loc2 = dir_ / "loc2";
  ASSERT_EQ(run("locate --sensors " + data("traces/example/sensors.csv") + " --traces " +
                data("traces/example/traces.csv") + " --speed 5300 --out " + loc2.string())
                .code,
            0);
  EXPECT_TRUE(fs::exists(loc2 / "arrivals.csv"));
  const fs::path loc3 = dir_ / "loc3";
  ASSERT_EQ(run("locate --sensors " + data("layouts/square-8.csv") + " --arrivals " +
                data("arrivals/example-square-8.csv") + " --speed auto --out " + loc3.string())
                .code,
            0);
  std::ifstream jf3(loc3 / "location.json");
  const auto j3 = nlohmann::json::parse(jf3);
  EXPECT_NEAR(j3["speed_m_s"].get<double>(), 5300.0, 100.0);
  expect_bad_input("locate --sensors " + data("arrivals/sensors.csv") + " --arrivals " +
                       data("arrivals/example.csv") + " --speed 0 --out " + loc3.string(),
                   "speed");
}

}  // namespace
