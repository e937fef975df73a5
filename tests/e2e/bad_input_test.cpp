// Bad input of the kinds users hit (issue 10): each exits 2 within seconds
// with one line naming the option or file, and writes nothing.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "tests/e2e/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using hvi::test::Cli;
using hvi::test::data;

class BadInput : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    sensors_ = write("s.csv", "id,y_m,z_m\na,0,0\nb,0.1,0\nc,0,0.1\n");
    arrivals_ = write("a.csv", "id,arrival_s,quality\na,1e-5,1\nb,2e-5,1\nc,3e-5,1\n");
  }
  std::string locate(const std::string& sensors, const std::string& arrivals,
                     const std::string& extra = "") {
    return "locate --sensors " + sensors + " --arrivals " + arrivals + " --speed 5000 " + extra +
           " --out " + (dir_ / "o").string();
  }
  std::string sensors_, arrivals_;
};

TEST_F(BadInput, OptionsOutOfRange) {
  expect_bad_input(locate(sensors_, arrivals_, "--threads 100000"), "--threads");
  expect_bad_input(locate(sensors_, arrivals_, "--threads -5"), "--threads");
  expect_bad_input("analyze " + data("traces/example/traces.csv") + " --origin-time nan --out " +
                       (dir_ / "an").string(),
                   "--origin-time");
  expect_bad_input("pick " + data("traces/example/traces.csv") + " --pre-trigger 1e9 --out " +
                       (dir_ / "p.csv").string(),
                   "--pre-trigger");
  EXPECT_FALSE(fs::exists(dir_ / "o"));
  EXPECT_FALSE(fs::exists(dir_ / "p.csv"));
}

TEST_F(BadInput, WorkBeyondItsBoundIsRefusedWithTheEstimate) {
  const std::string out = (dir_ / "d.csv").string();
  expect_bad_input("dispersion --material al2024 --thickness 0.002 --fmax 1e12 --out " + out,
                   "--force");
  expect_bad_input("dispersion --material al2024 --thickness 0.002 --points 10000000 --out " + out,
                   "about 190 s");
  expect_bad_input("dispersion --material al2024 --thickness 2 --out " + out, "0.1 m");
  EXPECT_FALSE(fs::exists(out));
  // Scenes: a spacing slip and a projectile larger than the plate hung before.
  const std::string sim = (dir_ / "sim").string();
  expect_bad_input("simulate " + data("scenes/default.toml") +
                       " --set resolution.sph_spacing_m=1e-7 --out " + sim,
                   "resolution.sph_spacing_m: the scene needs about 5.3e+14 SPH particles");
  expect_bad_input(
      "run " + data("scenes/default.toml") + " --set projectile.diameter_m=0.5 --out " + sim,
      "projectile.diameter_m: the scene needs about 1e+09 SPH particles");
  EXPECT_FALSE(fs::exists(dir_ / "sim" / "gauges.h5"));
}

TEST_F(BadInput, ImpossibleGeometryAndTimes) {
  // Millimetres in a metre column would locate 329 m away.
  const std::string mm = write("mm.csv", "id,y_m,z_m\na,0,0\nb,100,0\nc,0,100\n");
  expect_bad_input(locate(mm, arrivals_), "millimetres");
  const std::string huge = write("huge.csv", "id,y_m,z_m\na,1e300,0\nb,0,1e300\nc,1e300,1e300\n");
  expect_bad_input(locate(huge, arrivals_), "span");
  const std::string late =
      write("late.csv", "id,arrival_s,quality\na,1e300,1\nb,2e-5,1\nc,3e-5,1\n");
  expect_bad_input(locate(sensors_, late), "1e8 s");
  const std::string spread =
      write("spread.csv", "id,arrival_s,quality\na,1e-5,1\nb,2,1\nc,3e-5,1\n");
  expect_bad_input(locate(sensors_, spread), "not one event");
}

TEST_F(BadInput, MessagesStayOneShortLine) {
  std::string line = "id,y_m,z_m\na,0,0\nb,";
  line += std::string(200000, 'x');
  line += ",0\n";
  const std::string big = write("big.csv", line);
  const auto r = hvi::test::run(locate(big, arrivals_));
  EXPECT_EQ(r.code, 2);
  EXPECT_LT(r.err.size(), 1200u) << r.err.substr(0, 200);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

}  // namespace

namespace {

// SIGTERM stops a simulation cleanly: exit 143 (128 + 15), what was computed is
// written whole, no temporary file is left.
TEST_F(BadInput, SigtermStopsARunWith143AndNoTemporaries) {
  const fs::path out = dir_ / "sim";
  const std::string cmd = "timeout --preserve-status -s TERM 3 " + std::string(HVI_EXE) +
                          " simulate " + data("scenes/default.toml") + " --out " + out.string() +
                          " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace

namespace {

// Errors that used to surface only after a whole simulation, or never.
TEST_F(BadInput, SceneAndRunErrorsComeBeforeTheSimulation) {
  const std::string out = " --out " + (dir_ / "r").string();
  const std::string scene = data("scenes/default.toml");
  expect_bad_input("run " + scene + " --speed 1" + out, "--speed");
  expect_bad_input("simulate " + scene + " --set time.gauge_rate_hz=1e30" + out,
                   "time.gauge_rate_hz");
  expect_bad_input("simulate " + scene + " --set sensors.P2.y_m=0 --set sensors.P2.z_m=0.15" + out,
                   "coincides");
  expect_bad_input("run " + data("scenes/flyer-plate.toml") + out, "at least 3");
  expect_bad_input(
      "dispersion --cl 1e308 --ct 3000 --thickness 0.002 --out " + (dir_ / "d.csv").string(),
      "--cl/--ct");
  EXPECT_FALSE(fs::exists(dir_ / "r" / "summary.json"));
}

}  // namespace

namespace {

// Ids that share a file name get their own figures; an id no HDF5 dataset can
// be named after is refused; a thousand columns are refused with the estimate
// unless --force.
TEST_F(BadInput, AnalyzeKeepsFiguresApartAndBoundsItsWork) {
  std::string text = "time_s,a b,a_b,a:b\n";
  for (int k = 0; k < 64; ++k)
    text += std::to_string(k * 1e-6) + ",0," + std::to_string(k == 30 ? 1.0 : 0.0) + ",0\n";
  const std::string csv = write("ids.csv", text);
  const fs::path an = dir_ / "an";
  ASSERT_EQ(hvi::test::run("analyze " + csv + " --no-scalograms --out " + an.string()).code, 0);
  EXPECT_TRUE(fs::exists(an / "a_b_spectrum.png"));
  EXPECT_TRUE(fs::exists(an / "a_b-2_spectrum.png"));
  EXPECT_TRUE(fs::exists(an / "a_b-3_spectrum.png"));
  expect_bad_input("analyze " + write("slash.csv", "time_s,a/b\n0,1\n1e-6,2\n") + " --out " +
                       (dir_ / "s").string(),
                   "slash.csv:1: id 'a/b' holds a '/'");
  std::string wide = "time_s";
  for (int c = 0; c < 200; ++c) wide += ",c" + std::to_string(c);
  wide += "\n";
  for (int k = 0; k < 8; ++k) {
    wide += std::to_string(k * 1e-6);
    for (int c = 0; c < 200; ++c) wide += ",0";
    wide += "\n";
  }
  expect_bad_input("analyze " + write("wide.csv", wide) + " --out " + (dir_ / "w").string(),
                   "--force");
}

}  // namespace

namespace {

// Exit code and stderr of hvi run under a file-size limit (ulimit -f, in KB).
hvi::test::Result run_limited(int kilobytes, const std::string& args, const fs::path& err) {
  const std::string cmd = "ulimit -f " + std::to_string(kilobytes) + "; " + std::string(HVI_EXE) +
                          " " + args + " >/dev/null 2>" + err.string();
  const int status = std::system(cmd.c_str());
  hvi::test::Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

void expect_no_temporaries(const fs::path& dir) {
  if (!fs::exists(dir)) return;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// A full disk (here a file-size limit) is bad luck, not a crash: one line,
// exit 1, no file under its final name, no temporary left. HDF5 writes (the
// run's snapshots and gauges.h5) and text writes (the analysis's figures).
TEST_F(BadInput, AFullDiskStopsCleanlyWithOneLine) {
  const fs::path out = dir_ / "full";
  const auto run = run_limited(200, "run " + data("scenes/default.toml") + " --out " + out.string(),
                               dir_ / "run.err");
  EXPECT_EQ(run.code, 1) << run.err;
  EXPECT_EQ(run.err.rfind("hvi: error: ", 0), 0u) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_NE(run.err.find("File too large"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out / "gauges.h5"));
  expect_no_temporaries(out);

  const fs::path an = dir_ / "an";
  const auto analyze =
      run_limited(4, "analyze " + data("traces/default-run/traces.csv") + " --out " + an.string(),
                  dir_ / "an.err");
  EXPECT_EQ(analyze.code, 1) << analyze.err;
  EXPECT_EQ(std::count(analyze.err.begin(), analyze.err.end(), '\n'), 1) << analyze.err;
  EXPECT_NE(analyze.err.find("cannot write"), std::string::npos) << analyze.err;
  expect_no_temporaries(an);
}

// An output file whose name is taken by a directory is bad input (exit 2), not
// a failed rename (exit 1).
TEST_F(BadInput, AnOutputNameTakenByADirectory) {
  fs::create_directories(dir_ / "picks.csv");
  expect_bad_input(
      "pick " + data("traces/default-run/traces.csv") + " --out " + (dir_ / "picks.csv").string(),
      "is a directory");
}

// A writer killed outright leaves "<name>.tmp-<pid>"; the next write of that
// name removes it (its process is gone), and keeps another live process's.
TEST_F(BadInput, TemporariesOfDeadProcessesAreRemoved) {
  const fs::path out = dir_ / "picks.csv";
  write("picks.csv.tmp-999999999", "half");
  const std::string live = "picks.csv.tmp-" + std::to_string(::getpid());
  write(live, "mine");
  ASSERT_EQ(
      hvi::test::run("pick " + data("traces/default-run/traces.csv") + " --out " + out.string())
          .code,
      0);
  EXPECT_FALSE(fs::exists(dir_ / "picks.csv.tmp-999999999"));
  EXPECT_TRUE(fs::exists(dir_ / live));
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace

namespace {

// A second command into the same --out leaves no figure of the first behind
// (they would read as this run's), and the user's own files stay.
TEST_F(BadInput, ASecondRunIntoTheSameOutLeavesNothingStale) {
  const fs::path an = dir_ / "an";
  auto traces = [&](const std::string& name, const std::string& id) {
    std::string text = "time_s," + id + "\n";
    for (int k = 0; k < 64; ++k)
      text += std::to_string(k * 1e-6) + "," + std::to_string(k == 30 ? 1.0 : 0.0) + "\n";
    return write(name, text);
  };
  ASSERT_EQ(hvi::test::run("analyze " + traces("one.csv", "first") + " --no-scalograms --out " +
                           an.string())
                .code,
            0);
  ASSERT_TRUE(fs::exists(an / "first_spectrum.png"));
  std::ofstream(an / "my-notes.txt") << "mine";
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  ASSERT_EQ(hvi::test::run("analyze " + traces("two.csv", "second") + " --no-scalograms --out " +
                           an.string())
                .code,
            0);
  EXPECT_TRUE(fs::exists(an / "second_spectrum.png"));
  EXPECT_FALSE(fs::exists(an / "first_spectrum.png"));
  EXPECT_TRUE(fs::exists(an / "my-notes.txt"));
}

// summary.json taken by a directory: refused before the simulation, so no
// gauges.h5 is left without its summary.
TEST_F(BadInput, ATakenSummaryNameIsRefusedBeforeSimulating) {
  const fs::path out = dir_ / "sim";
  fs::create_directories(out / "summary.json");
  expect_bad_input("simulate " + data("scenes/pencil-lead-break.toml") + " --out " + out.string(),
                   "summary.json: is a directory");
  EXPECT_FALSE(fs::exists(out / "gauges.h5"));
}

}  // namespace

namespace {

// A second round of broken inputs (a review that tried ~1200): each was a
// hang, an exit 1, an exit 0 on garbage, or valid input refused.
TEST_F(BadInput, SecondRoundOfBrokenInputs) {
  const std::string traces = data("traces/default-run/traces.csv");
  const std::string d = (dir_ / "d.csv").string();
  // Hang: a shear speed that multiplies the Lamb modes.
  expect_bad_input("dispersion --cl 6531 --ct 10 --thickness 0.002 --out " + d, "--ct");
  // Exit 1: degenerate roots, an empty or impossible output name.
  expect_bad_input("dispersion --material al2024 --thickness 1e-9 --out " + d, "--fmin");
  expect_bad_input("pick " + traces + " --out ''", "--out: an empty value");
  expect_bad_input("convert " + traces + " --out " + (dir_ / "none" / "x.h5").string(),
                   "does not exist");
  // A device or a pipe: read for ever, or replaced by a regular file.
  expect_bad_input("convert /dev/zero --out " + (dir_ / "c.csv").string(), "not a regular file");
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  expect_bad_input("pick " + traces + " --out " + (dir_ / "fifo").string(), "not a regular file");
  EXPECT_FALSE(fs::is_regular_file(dir_ / "fifo"));
  // Exit 0 on garbage: options without a range, ids hvi cannot read back.
  expect_bad_input(locate(sensors_, arrivals_, "--region -1e300,1e300,-1,1"), "--region");
  expect_bad_input(locate(sensors_, arrivals_, "--sigma-t 1e-300"), "--sigma-t");
  expect_bad_input(locate(sensors_, arrivals_, "--true-y nan --true-z 0"), "--true-y");
  expect_bad_input(locate(sensors_, arrivals_, "--pixel 0"), "--pixel");
  expect_bad_input(locate(sensors_, arrivals_, "--region ''"), "--region: an empty value");
  expect_bad_input("events " + data("recordings/vallen-steel-plate/sample.pridb") + " --sensors " +
                       write("far.csv", "id,y_m,z_m\nch1,0,0\nch2,60,0.6\nch3,0,0.5\n") +
                       " --speed 5000 --out " + (dir_ / "ev").string(),
                   "the sensors span 60 m");
  expect_bad_input("pick " + traces + " --method sta-lta --sta 0 --out " + d, "--sta");
  const std::string scene = data("scenes/pencil-lead-break.toml");
  expect_bad_input("simulate " + scene + " --set 'sensors=[{id=\"a,b\",y_m=0.1,z_m=0}]' --out " +
                       (dir_ / "s").string(),
                   "holds a '/', ','");
  expect_bad_input(
      "simulate " + scene + " --set resolution.fe_layers=1.5 --out " + (dir_ / "s").string(),
      "whole number");
  expect_bad_input(
      "simulate " + scene + " --set force.amplitude_n=1e300 --out " + (dir_ / "s").string(),
      "force.amplitude_n");
  std::string vaex;
  {
    std::ifstream in(data("recordings/vallen-steel-plate/sample.vaex"));
    vaex.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto at = vaex.find("X=\"", vaex.find("<ChannelPos"));
  ASSERT_NE(at, std::string::npos);
  vaex.replace(at, 3, "X=\"abc");
  expect_bad_input("locate --sensors " + write("bad.vaex", vaex) + " --arrivals " + arrivals_ +
                       " --speed 5000 --out " + (dir_ / "o").string(),
                   "X, Y finite numbers");
  // Valid input refused: a 1 kHz record gets its dispersion curves.
  std::string slow = "time_s,a\n";
  for (int k = 0; k < 64; ++k) slow += std::to_string(k * 1e-3) + "," + (k == 9 ? "1" : "0") + "\n";
  EXPECT_EQ(hvi::test::run("analyze " + write("slow.csv", slow) +
                           " --material al2024 --thickness 0.002 --no-scalograms --out " +
                           (dir_ / "an").string())
                .code,
            0);
  EXPECT_EQ(hvi::test::run("--version").code, 0);
}

}  // namespace
