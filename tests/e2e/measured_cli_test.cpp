// Measured data through the command, as the acceptance runs it: a
// Vallen pencil-lead break located from its waveforms and from its hits, the
// bearing file converted and analysed, the simulator's gauges.h5 read back,
// and the default scene's noise-free traces timed at first contact.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/csv.hpp"
#include "core/io.hpp"
#include "dsp/pickers.hpp"
#include "locate/locator.hpp"
#include "tests/e2e/cli_support.hpp"
#include "vallen/sqlite.hpp"
#include "vallen/vallen.hpp"

namespace {

namespace fs = std::filesystem;
using hvi::test::Cli;
using hvi::test::data;
using hvi::test::run;

const std::string kSteel = data("recordings/vallen-steel-plate/");
const std::string kBearing = data("recordings/vallen-bearing/");

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST_F(Cli, LocatesAVallenPencilLeadBreakFromItsWaveforms) {
  const std::string out = (dir_ / "v").string();
  ASSERT_EQ(run("locate --sensors " + kSteel + "sample.vaex --traces " + kSteel +
                "sample.tradb --speed 5000 --out " + out)
                .code,
            0);
  const auto j = read_json(fs::path(out) / "location.json");
  EXPECT_LT(std::hypot(j["y_m"].get<double>() - 0.222, j["z_m"].get<double>() - 0.366), 3e-3);
  EXPECT_EQ(j["sensors_used"].size(), 4u);
  EXPECT_TRUE(fs::exists(fs::path(out) / "arrivals.csv"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "image.png"));
  // The .vaex beside the .tradb is the default sensor layout.
  ASSERT_EQ(run("locate --traces " + kSteel + "sample.tradb --speed 5000 --out " + out).code, 0);
}

TEST_F(Cli, EventsFromVallenHitsAndFromWaveforms) {
  for (const std::string& file : {kSteel + "sample.pridb", kSteel + "sample.tradb"}) {
    const fs::path out = dir_ / "e";
    ASSERT_EQ(run("events " + file + " --speed 5000 --out " + out.string()).code, 0) << file;
    const hvi::io::CsvTable t = hvi::io::read_csv(out / "events.csv");
    EXPECT_EQ(t.header,
              (std::vector<std::string>{"event", "time_s", "y_m", "z_m", "sigma_y_m", "sigma_z_m",
                                        "speed_m_s", "sensors_used", "rms_residual_s", "status"}));
    ASSERT_EQ(t.rows.size(), 1u) << file;
    const double y = hvi::io::parse_number(t, t.rows[0], 2),
                 z = hvi::io::parse_number(t, t.rows[0], 3);
    EXPECT_LT(std::hypot(y - 0.222, z - 0.366), 3e-3) << file;
    EXPECT_EQ(t.rows[0].cells[7], "ch1;ch2;ch3;ch4");
    EXPECT_EQ(t.rows[0].cells[9], "located");
    EXPECT_TRUE(fs::exists(out / "events.png"));
    EXPECT_EQ(read_json(out / "events.json")["events"][0]["arrivals"].size(), 4u);
  }
}

// A test file with two breaks 50 ms apart on a square array, written as a
// Vallen pair of files: two events, each at its own position.
TEST_F(Cli, EventsGroupsHitsOfTwoBreaks) {
  const std::string sensors =
      write("s.csv", "id,y_m,z_m\nch1,0,0\nch2,0.5,0\nch3,0.5,0.5\nch4,0,0.5\n");
  const double v = 5000.0;
  const double src[2][2] = {{0.12, 0.31}, {0.40, 0.07}};
  const double pos[4][2] = {{0, 0}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
  std::vector<hvi::vallen::Hit> hits;
  for (int e = 0; e < 2; ++e)
    for (int c = 0; c < 4; ++c) {
      const double d = std::hypot(pos[c][0] - src[e][0], pos[c][1] - src[e][1]);
      hits.push_back({0, 1.0 + 0.05 * e + d / v, c + 1, 0, 0.01, 1e-4});
      // A late reflection on the same channel must not open an event or join twice.
      if (c == 0) hits.push_back({0, 1.0 + 0.05 * e + d / v + 20e-6, c + 1, 0, 0.001, 1e-4});
    }
  const std::string pridb = (dir_ / "two.pridb").string();
  hvi::vallen::write_pridb(pridb, hits);
  const fs::path out = dir_ / "e";
  ASSERT_EQ(
      run("events " + pridb + " --sensors " + sensors + " --speed 5000 --out " + out.string()).code,
      0);
  const hvi::io::CsvTable t = hvi::io::read_csv(out / "events.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  for (int e = 0; e < 2; ++e) {
    EXPECT_NEAR(hvi::io::parse_number(t, t.rows[e], 2), src[e][0], 1e-3);
    EXPECT_NEAR(hvi::io::parse_number(t, t.rows[e], 3), src[e][1], 1e-3);
  }
  EXPECT_EQ(read_json(out / "events.json")["events"][0]["repeated_hits_dropped"], 1);

  // A test of more events than a few minutes locate is refused up front.
  std::vector<hvi::vallen::Hit> many;
  for (int e = 0; e < 5001; ++e)
    for (int c = 0; c < 4; ++c)
      many.push_back({0, 1.0 + 0.05 * e + 1e-5 * c, c + 1, 0, 0.01, 1e-4});
  const std::string big = (dir_ / "many.pridb").string();
  hvi::vallen::write_pridb(big, many);
  const auto refused = run("events " + big + " --sensors " + sensors + " --speed 5000 --out " +
                           (dir_ / "m").string());
  EXPECT_EQ(refused.code, 2) << refused.err;
  EXPECT_NE(refused.err.find("5001 events, more than the 5000"), std::string::npos) << refused.err;
}

TEST_F(Cli, ConvertsTheBearingFileAndAnalyzesIt) {
  const std::string h5 = (dir_ / "b.h5").string();
  ASSERT_EQ(run("convert " + kBearing + "bearing.tradb --out " + h5).code, 0);
  const hvi::TraceSet set = hvi::io::read_traces(h5);
  ASSERT_EQ(set.traces.size(), 1u);
  EXPECT_EQ(set.samples(), 490u * 5000u);
  EXPECT_DOUBLE_EQ(set.dt_s, 2e-6);
  const std::string an = (dir_ / "an").string();
  ASSERT_EQ(run("analyze " + h5 + " --out " + an).code, 0);
  const auto j = read_json(fs::path(an) / "analysis.json");
  EXPECT_EQ(j["samples"], 490u * 5000u);
  EXPECT_GT(j["traces"][0]["peak_frequency_hz"].get<double>(), 1e3);
  // The steel-plate records through CSV: four channels on one grid.
  const std::string csv = (dir_ / "s.csv").string();
  ASSERT_EQ(run("convert " + kSteel + "sample.tradb --trai 1-4 --out " + csv).code, 0);
  EXPECT_EQ(hvi::io::read_traces(csv).traces.size(), 4u);
  expect_bad_input("convert " + kSteel + "sample.tradb --out " + (dir_ / "x.txt").string(),
                   "--out");
  expect_bad_input("convert " + kSteel + "sample.tradb --trai 9 --out " + csv, "TRAI 9");
}

TEST_F(Cli, CorruptVallenFilesExit2WithOneLine) {
  const std::string text = write("x.tradb", "not sqlite");
  expect_bad_input("pick " + text + " --out " + (dir_ / "a.csv").string(), "not an SQLite");
  const fs::path copy = dir_ / "c.tradb";
  fs::copy_file(kSteel + "sample.tradb", copy);
  fs::permissions(copy, fs::perms::owner_write, fs::perm_options::add);
  {
    hvi::vallen::sql::Database db(copy, true);
    db.exec("UPDATE tr_data SET Data = substr(Data, 1, 1000) WHERE TRAI = 3");
  }
  expect_bad_input("locate --sensors " + kSteel + "sample.vaex --traces " + copy.string() +
                       " --speed 5000 --out " + (dir_ / "o").string(),
                   "TRAI 3");
  EXPECT_FALSE(fs::exists(dir_ / "o" / "location.json"));
  expect_bad_input("events " + kSteel + "sample.pridb --tradb " + (dir_ / "c.tradb").string() +
                       " --speed 5000 --out " + (dir_ / "o").string(),
                   "TRAI 3");
  // A hit whose record is missing from the records file.
  const fs::path partial = dir_ / "p.tradb";
  fs::copy_file(kSteel + "sample.tradb", partial);
  fs::permissions(partial, fs::perms::owner_write, fs::perm_options::add);
  {
    hvi::vallen::sql::Database db(partial, true);
    db.exec("DELETE FROM tr_data WHERE TRAI = 2");
  }
  expect_bad_input("events " + kSteel + "sample.pridb --tradb " + partial.string() +
                       " --speed 5000 --out " + (dir_ / "o").string(),
                   "a hit has no record");
}

// The simulator's own gauges.h5 is a TRACES file and a sensors file.
TEST_F(Cli, ReadsTheSimulatorsGaugesFile) {
  const fs::path out = dir_ / "sim";
  ASSERT_EQ(run("simulate " + data("scenes/pencil-lead-break.toml") +
                " --set time.end_s=20e-6 --out " + out.string())
                .code,
            0);
  const std::string gauges = (out / "gauges.h5").string();
  ASSERT_EQ(run("pick " + gauges + " --out " + (dir_ / "a.csv").string()).code, 0);
  const hvi::TraceSet set = hvi::io::read_traces(gauges);
  const hvi::TraceSet csv = hvi::io::read_traces(out / "traces.csv");
  ASSERT_EQ(set.traces.size(), csv.traces.size());
  EXPECT_EQ(set.samples(), csv.samples());
  ASSERT_EQ(run("analyze " + gauges + " --out " + (dir_ / "an").string()).code, 0);
  // Its gauge positions, read in a child process, are the scene's sensors.
  const auto sensors = hvi::io::read_gauge_sensors_h5(gauges);
  const auto in_process = hvi::io::read_gauge_sensors_h5_in_process(gauges);
  ASSERT_EQ(sensors.size(), in_process.size());
  ASSERT_GE(sensors.size(), 3u);
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    EXPECT_EQ(sensors[i].id, in_process[i].id);
    EXPECT_EQ(sensors[i].y_m, in_process[i].y_m);
    EXPECT_EQ(sensors[i].z_m, in_process[i].z_m);
    EXPECT_NE(set.find(sensors[i].id + ".top"), nullptr) << sensors[i].id;
  }
}

// The default scene's traces (data/traces/default-run, written by `hvi run
// data/scenes/default.toml`): noise-free, with the smooth precursor an explicit
// solver puts ahead of each front. The fitted source time is the first contact
// (0.4 mm gap at 4117 m/s: 0.097 us) within 0.3 us, and with the speed free the
// S0 plate speed (5585 m/s) within 2 %.
TEST(DefaultRun, NoiseFreeTracesGiveTheContactTimeAndThePlateSpeed) {
  const hvi::TraceSet traces = hvi::io::read_traces(data("traces/default-run/traces.csv"));
  const auto sensors = hvi::io::read_sensors(data("traces/default-run/sensors.csv"));
  const auto arrivals = hvi::dsp::pick_arrivals(traces, {.screen_s0 = true});
  hvi::locate::Options o;
  o.region = hvi::locate::Region{-0.2, 0.2, -0.2, 0.2};
  o.speed_m_s = 5584.67;
  const auto fixed = hvi::locate::locate(sensors, arrivals, o);
  const double contact = 0.4e-3 / 4117.0;
  EXPECT_NEAR(fixed.t0_s, contact, 0.3e-6);
  EXPECT_LT(std::hypot(fixed.y_m, fixed.z_m), 0.5e-3);
  o.speed_m_s.reset();
  const auto free = hvi::locate::locate(sensors, arrivals, o);
  EXPECT_NEAR(free.speed_m_s, 5584.67, 0.02 * 5584.67);
  // The rule these traces defeated before (a threshold a few noise floors up)
  // fires microseconds early and puts the source before the impact.
  const auto early = hvi::dsp::pick_arrivals(
      traces, {.method = hvi::dsp::PickMethod::threshold, .noise_floor_fraction = 1e-3});
  o.speed_m_s = 5584.67;
  EXPECT_LT(hvi::locate::locate(sensors, early, o).t0_s, -1e-6);
}

// A mode that cannot have arrived is reported as not arrived, not as a pick in
// the S0 leakage: A0 (fastest ~3250 m/s) reaches 0.15-0.18 m after the 45 us record.
TEST_F(Cli, A0ThatHasNotArrivedIsNull) {
  const std::string an = (dir_ / "an").string();
  ASSERT_EQ(run("analyze " + data("traces/default-run/traces.csv") +
                " --material al2024 --thickness 0.002 --source 0,0 --no-scalograms --out " + an)
                .code,
            0);
  const auto j = read_json(fs::path(an) / "analysis.json");
  for (const auto& t : j["traces"]) {
    const std::string id = t["id"];
    EXPECT_FALSE(t["S0"]["arrival_s"].is_null()) << id;
    if (id == "P3") {  // 0.12 m: A0 arrives at ~37 us
      EXPECT_GT(t["A0"]["arrival_s"].get<double>(), 33e-6);
    } else {
      EXPECT_TRUE(t["A0"]["arrival_s"].is_null()) << id;
      EXPECT_EQ(t["A0"]["pick_quality"], 0.0) << id;
      EXPECT_NE(t["A0"]["note"].get<std::string>().find("not arrived"), std::string::npos);
    }
  }
}

}  // namespace
