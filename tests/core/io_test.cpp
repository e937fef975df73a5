// Readers reject every kind of broken file with an InputError naming the file
// (and line); writers round-trip.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "core/error.hpp"
#include "core/io.hpp"

namespace fs = std::filesystem;

namespace {

class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hvi_io_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // Returns the message of the InputError thrown by f, or "" if none.
  template <class F>
  static std::string error_of(F&& f) {
    try {
      f();
    } catch (const hvi::InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(IoTest, SensorsRoundTrip) {
  const std::vector<hvi::Sensor> in{{"a", 0.0, 0.15}, {"b", -0.127, 0.127}};
  hvi::io::write_sensors(dir_ / "s.csv", in);
  const auto out = hvi::io::read_sensors(dir_ / "s.csv");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].id, "b");
  EXPECT_DOUBLE_EQ(out[1].y_m, -0.127);
}

TEST_F(IoTest, BrokenSensorFiles) {
  struct Case {
    const char* name;
    const char* text;
    const char* expect;  // fragment of the message
  };
  const Case cases[] = {
      {"empty.csv", "", "empty file"},
      {"header.csv", "name,y,z\na,0,0\n", "expected header 'id,y_m,z_m'"},
      {"ragged.csv", "id,y_m,z_m\na,0,0\nb,1\n", "ragged.csv:3: expected 3 cells, got 2"},
      {"text.csv", "id,y_m,z_m\na,zero,0\n", "ragged.csv"},
      {"nan.csv", "id,y_m,z_m\na,nan,0\n", "nan.csv:2: column 'y_m': expected a finite number"},
      {"inf.csv", "id,y_m,z_m\na,0,inf\n", "inf.csv:2: column 'z_m'"},
      {"dup.csv", "id,y_m,z_m\na,0,0\na,1,1\n", "duplicate sensor id 'a'"},
      {"coincident.csv", "id,y_m,z_m\na,0.1,0\nb,0.1,0\n", "coincides with sensor 'a'"},
      {"noid.csv", "id,y_m,z_m\n,0.1,0\n", "empty id"},
      {"none.csv", "id,y_m,z_m\n", "no sensors"},
  };
  for (const auto& c : cases) {
    const auto p = file(c.name, c.text);
    const std::string msg = error_of([&] { hvi::io::read_sensors(p); });
    ASSERT_FALSE(msg.empty()) << c.name;
    EXPECT_NE(msg.find(c.name), std::string::npos) << msg;
    if (std::string(c.name) != "text.csv") {
      EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
    }
  }
  EXPECT_NE(error_of([&] { hvi::io::read_sensors(dir_ / "missing.csv"); }).find("cannot open"),
            std::string::npos);
}

TEST_F(IoTest, TracesCsvRoundTripAndHdf5) {
  hvi::TraceSet set;
  set.t0_s = 1e-6;
  set.dt_s = 1e-7;
  set.traces = {{"s1.top", {0.0, 1.5e-6, -2.0e-6, 3.0e-7}}, {"s1.bottom", {0.0, 1.0, 2.0, 3.0}}};
  hvi::io::write_traces(dir_ / "t.csv", set);
  hvi::io::write_traces(dir_ / "t.h5", set);
  for (const char* name : {"t.csv", "t.h5"}) {
    const auto back = hvi::io::read_traces(dir_ / name);
    ASSERT_EQ(back.traces.size(), 2u) << name;
    EXPECT_EQ(back.traces[0].id, "s1.top");
    EXPECT_NEAR(back.dt_s, 1e-7, 1e-16);
    EXPECT_NEAR(back.t0_s, 1e-6, 1e-16);
    EXPECT_NEAR(back.traces[0].samples[2], -2.0e-6, 1e-13);
  }
  EXPECT_FALSE(fs::exists(dir_ / ("t.csv.tmp")));
}

// HDF5 stamps datasets with their creation time by default; ours are written
// without, so the same traces written a second later are the same bytes.
TEST_F(IoTest, Hdf5TracesAreByteReproducible) {
  hvi::TraceSet set;
  set.t0_s = 0.0;
  set.dt_s = 1e-7;
  set.traces = {{"s1.top", {0.0, 1.5e-6, -2.0e-6}}, {"s1.bottom", {0.0, 1.0, 2.0}}};
  auto bytes = [](const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  hvi::io::write_traces(dir_ / "a.h5", set);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // timestamps have 1 s steps
  hvi::io::write_traces(dir_ / "b.h5", set);
  const std::string a = bytes(dir_ / "a.h5"), b = bytes(dir_ / "b.h5");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "the two files differ";
}

TEST_F(IoTest, BrokenTraceFiles) {
  struct Case {
    const char* name;
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"empty.csv", "", "empty file"},
      {"notime.csv", "t,a\n0,1\n1,2\n", "expected header 'time_s"},
      {"nocols.csv", "time_s\n0\n1\n", "no trace columns"},
      {"ragged.csv", "time_s,a,b\n0,1,2\n1e-7,1\n", "ragged.csv:3: expected 3 cells"},
      {"text.csv", "time_s,a\n0,1\n1e-7,x\n",
       "text.csv:3: column 'a': expected a finite number, got 'x'"},
      {"nan.csv", "time_s,a\n0,1\n1e-7,NaN\n", "nan.csv:3"},
      {"inf.csv", "time_s,a\n0,-inf\n1e-7,1\n", "inf.csv:2"},
      {"nonuniform.csv", "time_s,a\n0,1\n1e-7,1\n3e-7,1\n4e-7,1\n",
       "nonuniform.csv:4: non-uniform sampling"},
      {"decreasing.csv", "time_s,a\n1e-7,1\n0,1\n", "time column must increase"},
      {"one.csv", "time_s,a\n0,1\n", "at least 2 samples"},
      {"dup.csv", "time_s,a,a\n0,1,1\n1e-7,1,1\n", "duplicate trace id 'a'"},
  };
  for (const auto& c : cases) {
    const auto p = file(c.name, c.text);
    const std::string msg = error_of([&] { hvi::io::read_traces(p); });
    ASSERT_FALSE(msg.empty()) << c.name;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
  }
  const auto bad_h5 = file("bad.h5", "this is not hdf5");
  EXPECT_NE(error_of([&] { hvi::io::read_traces(bad_h5); }).find("not an HDF5 file"),
            std::string::npos);
}

TEST_F(IoTest, SamplingMismatchBetweenFilesIsAnError) {
  const auto one_mhz = file("a.csv", "time_s,a\n0,1\n1e-6,2\n2e-6,3\n");
  const auto two_mhz = file("b.csv", "time_s,b\n0,1\n5e-7,2\n1e-6,3\n");
  const auto also_one = file("c.csv", "time_s,c\n0,1\n1e-6,2\n2e-6,3\n");
  const std::string msg = error_of([&] {
    hvi::io::read_traces(std::vector<fs::path>{one_mhz, two_mhz});
  });
  EXPECT_NE(msg.find("b.csv: sampling rate 2e+06 Hz differs from 1e+06 Hz"), std::string::npos)
      << msg;
  const auto merged = hvi::io::read_traces(std::vector<fs::path>{one_mhz, also_one});
  EXPECT_EQ(merged.traces.size(), 2u);
  EXPECT_NE(error_of([&] {
              hvi::io::read_traces(std::vector<fs::path>{one_mhz, one_mhz});
            }).find("duplicate trace id 'a'"),
            std::string::npos);
}

TEST_F(IoTest, TracesMustNameSensors) {
  hvi::TraceSet set;
  set.dt_s = 1e-7;
  set.traces = {{"s1.top", {0, 1}}, {"s2", {0, 1}}};
  const std::vector<hvi::Sensor> sensors{{"s1", 0, 0}};
  const std::string msg =
      error_of([&] { hvi::io::check_traces_match_sensors(set, sensors, "t.csv"); });
  EXPECT_NE(msg.find("t.csv: trace 's2' names no sensor"), std::string::npos) << msg;
  const std::vector<hvi::Sensor> both{{"s1", 0, 0}, {"s2", 1, 0}};
  EXPECT_NO_THROW(hvi::io::check_traces_match_sensors(set, both, "t.csv"));
}

TEST_F(IoTest, ArrivalsRoundTripAndErrors) {
  const std::vector<hvi::Arrival> in{{"a", 1.25e-5, 0.9}, {"dead", std::nullopt, 0.0}};
  hvi::io::write_arrivals(dir_ / "a.csv", in);
  const auto out = hvi::io::read_arrivals(dir_ / "a.csv");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(*out[0].arrival_s, 1.25e-5, 1e-15);
  EXPECT_FALSE(out[1].arrival_s.has_value());
  EXPECT_NE(error_of([&] {
              hvi::io::read_arrivals(file("q.csv", "id,arrival_s,quality\na,1e-5,1.5\n"));
            }).find("q.csv:2: column 'quality': expected a number in [0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              hvi::io::read_arrivals(file("e.csv", "id,arrival_s,quality\na,,0.5\n"));
            }).find("quality must be 0"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              hvi::io::read_arrivals(file("h.csv", "id,time,quality\na,1,1\n"));
            }).find("expected header 'id,arrival_s,quality'"),
            std::string::npos);
}

TEST(GaugeId, StripsFaceSuffix) {
  EXPECT_EQ(hvi::io::gauge_id("s1.top"), "s1");
  EXPECT_EQ(hvi::io::gauge_id("s1.bottom"), "s1");
  EXPECT_EQ(hvi::io::gauge_id("s1"), "s1");
  EXPECT_EQ(hvi::io::gauge_id(".top"), ".top");
}

}  // namespace
