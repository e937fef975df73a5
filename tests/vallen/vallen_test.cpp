// Vallen readers against independently decoded reference values (the bearing
// file), files written here with events at known positions (raw and FLAC), and
// every kind of corrupt file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "dsp/records.hpp"
#include "vallen/sqlite.hpp"
#include "vallen/vallen.hpp"

namespace hvi::vallen {
namespace {

namespace fs = std::filesystem;

const fs::path kBearing = fs::path(HVI_DATA_DIR) / "recordings/vallen-bearing";
const fs::path kSteel = fs::path(HVI_DATA_DIR) / "recordings/vallen-steel-plate";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

class VallenFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hvi_vallen_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Every one of the 490 bearing records (FLAC) decodes to the reference's
// first value, peak, rms and sum within 1e-9 V, with its stated time base.
TEST(VallenReference, BearingRecordsDecodeToTheReferenceValues) {
  const auto records = read_tradb(kBearing / "bearing.tradb");
  const io::CsvTable ref = io::read_csv(kBearing / "reference-transients.csv");
  ASSERT_EQ(records.size(), ref.rows.size());
  ASSERT_EQ(records.size(), 490u);
  std::map<std::string, std::size_t> col;
  for (std::size_t c = 0; c < ref.header.size(); ++c) col[ref.header[c]] = c;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    const auto& row = ref.rows[i];
    auto num = [&](const char* name) { return io::parse_number(ref, row, col.at(name)); };
    ASSERT_EQ(r.trai, static_cast<std::int64_t>(num("trai")));
    EXPECT_EQ(r.chan, static_cast<int>(num("chan")));
    EXPECT_NEAR(r.time_s, num("time_s"), 1e-9);
    EXPECT_EQ(r.pretrigger, static_cast<std::size_t>(num("pretrigger")));
    EXPECT_EQ(r.sample_rate_hz, num("sample_rate_hz"));
    ASSERT_EQ(r.volts.size(), static_cast<std::size_t>(num("samples")));
    EXPECT_EQ(r.data_format, static_cast<int>(num("data_format")));
    EXPECT_NEAR(r.tr_mv, num("tr_mv"), 1e-15);
    double peak = 0.0, sum = 0.0, sq = 0.0;
    for (double v : r.volts) {
      peak = std::max(peak, std::abs(v));
      sum += v;
      sq += v * v;
    }
    EXPECT_NEAR(r.volts.front(), num("first_v"), 1e-9) << "TRAI " << r.trai;
    EXPECT_NEAR(peak, num("max_abs_v"), 1e-9) << "TRAI " << r.trai;
    EXPECT_NEAR(std::sqrt(sq / static_cast<double>(r.volts.size())), num("rms_v"), 1e-9);
    EXPECT_NEAR(sum, num("sum_v"), 1e-9) << "TRAI " << r.trai;
  }
}

// Continuous-mode records of one channel join into one stream: 490 x 5000 samples.
TEST(VallenReference, BearingRecordsJoinIntoOneContinuousChannel) {
  std::vector<Record> recs;
  for (const auto& r : read_tradb(kBearing / "bearing.tradb")) recs.push_back(to_record(r));
  const TraceSet set = dsp::assemble_records(recs);
  ASSERT_EQ(set.traces.size(), 1u);
  EXPECT_EQ(set.traces[0].id, "ch1");
  EXPECT_EQ(set.samples(), 490u * 5000u);
  EXPECT_DOUBLE_EQ(set.dt_s, 2e-6);
  EXPECT_EQ(set.traces[0].samples[5000], recs[1].samples[0]);
}

TEST(VallenReference, SteelPlateHitsRecordsAndSetup) {
  const auto hits = read_pridb_hits(kSteel / "sample.pridb");
  ASSERT_EQ(hits.size(), 4u);
  // Vallen's hit times relative to the first (README): ch3 0, ch2 3.7, ch4 41.9, ch1 43.3 us.
  const std::map<int, double> rel{{3, 0.0}, {2, 3.7e-6}, {4, 41.9e-6}, {1, 43.3e-6}};
  for (const auto& h : hits) {
    EXPECT_NEAR(h.time_s - hits.front().time_s, rel.at(h.chan), 1e-9) << h.chan;
    EXPECT_GT(h.trai, 0);
    ASSERT_TRUE(h.amplitude_v && h.threshold_v);
    EXPECT_NEAR(*h.threshold_v, 66 * 1.52226441093467e-6, 1e-12);
  }
  const auto recs = read_tradb(kSteel / "sample.tradb");
  ASSERT_EQ(recs.size(), 4u);
  for (const auto& r : recs) {
    EXPECT_EQ(r.pretrigger, 500u);
    EXPECT_EQ(r.sample_rate_hz, 5e6);
    EXPECT_EQ(r.data_format, 2);
    EXPECT_GT(r.volts.size(), 96000u);
    const auto hit =
        std::find_if(hits.begin(), hits.end(), [&](const Hit& h) { return h.trai == r.trai; });
    ASSERT_NE(hit, hits.end());
    EXPECT_NEAR(r.time_s, hit->time_s, 1e-12);  // the record is triggered by its hit
  }
  const auto sensors = read_vaex_sensors(kSteel / "sample.vaex");
  ASSERT_EQ(sensors.size(), 4u);
  EXPECT_EQ(sensors[0].id, "ch1");
  EXPECT_DOUBLE_EQ(sensors[0].y_m, 0.6);
  EXPECT_DOUBLE_EQ(sensors[2].z_m, 0.15);
  const auto selected = read_tradb(kSteel / "sample.tradb", parse_trai_list("2,4", "--trai"));
  ASSERT_EQ(selected.size(), 2u);
  EXPECT_EQ(selected[1].trai, 4);
}

TEST(VallenReference, TraiListsParseAndRejectGarbage) {
  EXPECT_EQ(parse_trai_list("1-3,7", "--trai").trai, (std::set<std::int64_t>{1, 2, 3, 7}));
  for (const char* bad : {"", "0", "a", "3-1", "1,,2", "-2", "1-"})
    EXPECT_THROW(parse_trai_list(bad, "--trai"), InputError) << bad;
}

// A record is written and read back bit for bit (quantised to its ADC step), raw and FLAC.
TEST_F(VallenFiles, WrittenRecordsReadBackRawAndFlac) {
  for (int format : {0, 2}) {
    TransientRecord r;
    r.trai = 7;
    r.chan = 2;
    r.time_s = 1.25;
    r.pretrigger = 100;
    r.sample_rate_hz = 2e6;
    r.data_format = format;
    r.tr_mv = 0.00305;
    for (int i = 0; i < 3000; ++i)
      r.volts.push_back(r.tr_mv * 1e-3 * std::round(800.0 * std::sin(0.01 * i * i)));
    const fs::path p = dir_ / ("f" + std::to_string(format) + ".tradb");
    write_tradb(p, {r});
    const auto back = read_tradb(p);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].data_format, format);
    EXPECT_EQ(back[0].pretrigger, 100u);
    EXPECT_NEAR(back[0].time_s, 1.25, 1e-12);
    ASSERT_EQ(back[0].volts.size(), r.volts.size());
    for (std::size_t i = 0; i < r.volts.size(); ++i)
      ASSERT_NEAR(back[0].volts[i], r.volts[i], 1e-15) << i;
  }
}

// Corrupt files are bad input with a message saying what is wrong.
TEST_F(VallenFiles, CorruptFilesAreRejectedWithTheReason) {
  TransientRecord r;
  r.trai = 1;
  r.chan = 1;
  r.pretrigger = 10;
  r.sample_rate_hz = 1e6;
  r.data_format = 2;
  r.tr_mv = 0.003;
  r.volts.assign(400, 0.0);
  for (int i = 100; i < 400; ++i) r.volts[i] = 3e-6 * std::round(100 * std::sin(0.3 * i));
  const fs::path good = dir_ / "good.tradb";
  write_tradb(good, {r});

  auto variant = [&](const std::string& name, const std::string& sql) {
    const fs::path p = dir_ / name;
    fs::copy_file(good, p);
    sql::Database db(p, true);
    db.exec(sql);
    return p;
  };
  std::ofstream(dir_ / "text.tradb") << "not a database at all";
  const std::vector<std::pair<fs::path, std::string>> cases{
      {dir_ / "text.tradb", "not an SQLite database"},
      {dir_ / "missing.tradb", "cannot open"},
      {variant("no_table.tradb", "DROP TABLE tr_params"), "no table 'tr_params'"},
      {variant("no_column.tradb", "ALTER TABLE tr_data DROP COLUMN Pretrigger"),
       "no column 'Pretrigger'"},
      {variant("no_timebase.tradb", "DELETE FROM tr_globalinfo WHERE Key = 'TimeBase'"),
       "no TimeBase"},
      {variant("format.tradb", "UPDATE tr_data SET DataFormat = 7"), "unknown DataFormat 7"},
      {variant("count.tradb", "UPDATE tr_data SET Samples = 399"), "399"},
      {variant("truncated.tradb", "UPDATE tr_data SET Data = substr(Data, 1, length(Data) / 2)"),
       "TRAI 1"},
      {variant("garbage.tradb", "UPDATE tr_data SET Data = zeroblob(200)"), "not a FLAC stream"},
      {variant("raw.tradb", "UPDATE tr_data SET DataFormat = 0"), "raw blob"},
      {variant("rate.tradb", "UPDATE tr_data SET SampleRate = 0"), "SampleRate"},
      {variant("param.tradb", "UPDATE tr_data SET ParamID = 99"), "names no row of tr_params"},
      {variant("pre.tradb", "UPDATE tr_data SET Pretrigger = 100000"), "Pretrigger"},
      {variant("dup.tradb",
               "INSERT INTO tr_data SELECT NULL, Time, TRAI, Status, ParamID, Chan, Pretrigger, "
               "Thr, SampleRate, Samples, DataFormat, Data FROM tr_data"),
       "duplicate TRAI"},
  };
  for (const auto& [path, expect] : cases) {
    const std::string msg = error_of([&] { read_tradb(path); });
    ASSERT_FALSE(msg.empty()) << path;
    EXPECT_NE(msg.find(expect), std::string::npos) << path << ": " << msg;
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
  }
  EXPECT_NE(error_of([&] { read_tradb(good, parse_trai_list("5", "--trai")); }).find("TRAI 5"),
            std::string::npos);
  RecordSelection tight;
  tight.max_samples = 100;
  EXPECT_NE(error_of([&] { read_tradb(good, tight); }).find("memory budget"), std::string::npos);

  // pridb
  const fs::path hits = dir_ / "hits.pridb";
  write_pridb(hits, {Hit{0, 1.0, 1, 1, 0.01, 1e-4}});
  EXPECT_EQ(read_pridb_hits(hits).size(), 1u);
  {
    sql::Database db(hits, true);
    db.exec("DELETE FROM ae_globalinfo");
  }
  EXPECT_NE(error_of([&] { read_pridb_hits(hits); }).find("no TimeBase"), std::string::npos);
  EXPECT_NE(error_of([&] { read_pridb_hits(good); }).find("no table 'ae_data'"), std::string::npos);
  // vaex
  std::ofstream(dir_ / "a.vaex") << "<Vallen_XML><ChannelGroup><ChannelPos Chan=\"1\" X=\"0\"/>";
  EXPECT_NE(error_of([&] { read_vaex_sensors(dir_ / "a.vaex"); }).find("XML"), std::string::npos);
  std::ofstream(dir_ / "b.vaex")
      << "<V><ChannelGroup><ChannelPos Chan=\"1\" X=\"0\"/></ChannelGroup></V>";
  EXPECT_NE(error_of([&] { read_vaex_sensors(dir_ / "b.vaex"); }).find("Chan, X and Y"),
            std::string::npos);
  std::ofstream(dir_ / "c.vaex") << "<V><ChannelGroup><ChannelPos Chan=\"1\" X=\"0\" Y=\"0\"/>"
                                    "<ChannelPos Chan=\"2\" X=\"0\" Y=\"0\"/></ChannelGroup></V>";
  EXPECT_NE(error_of([&] { read_vaex_sensors(dir_ / "c.vaex"); }).find("coincides"),
            std::string::npos);
  std::ofstream(dir_ / "d.vaex") << "<V/>";
  EXPECT_NE(error_of([&] { read_vaex_sensors(dir_ / "d.vaex"); }).find("no sensor positions"),
            std::string::npos);
}

}  // namespace
}  // namespace hvi::vallen
