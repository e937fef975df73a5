#include "vallen/vallen.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "core/error.hpp"
#include "vallen/flac.hpp"
#include "vallen/sqlite.hpp"

namespace hvi::vallen {

namespace fs = std::filesystem;

namespace {

double time_base(const sql::Database& db, const std::string& table) {
  const auto text = db.global(table, "TimeBase");
  if (!text) throw InputError(db.file(), table + " has no TimeBase");
  double v = 0.0;
  const auto [p, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
  if (ec != std::errc() || p != text->data() + text->size() || !(v > 0.0) || !std::isfinite(v))
    throw InputError(db.file(), table + ": TimeBase '" + *text + "' is not a positive number");
  // Ticks a second (Vallen's: 1e7): 1e300 would put every hit at 0, 1e-300 at 1e307 s.
  if (!(v >= 1e3 && v <= 1e12))
    throw InputError(db.file(), table + ": TimeBase '" + *text +
                                    "' is not a clock rate "
                                    "(expected 1e3 to 1e12 ticks a second)");
  return v;
}

std::string record_where(const std::string& file, std::int64_t trai) {
  return fmt::format("{}: TRAI {}", file, trai);
}

std::vector<std::int16_t> raw_int16(const unsigned char* data, std::size_t bytes,
                                    std::size_t expected, const std::string& where) {
  if (bytes != 2 * expected)
    throw InputError(where, fmt::format("raw blob holds {} bytes, {} samples need {}", bytes,
                                        expected, 2 * expected));
  std::vector<std::int16_t> out(expected);
  for (std::size_t i = 0; i < expected; ++i)
    out[i] = static_cast<std::int16_t>(static_cast<std::uint16_t>(data[2 * i]) |
                                       static_cast<std::uint16_t>(data[2 * i + 1]) << 8);
  return out;
}

}  // namespace

std::string channel_id(int chan) {
  return "ch" + std::to_string(chan);
}

RecordSelection parse_trai_list(std::string_view text, const std::string& option) {
  RecordSelection sel;
  const std::string expected =
      "expected TRAIs like '3', '1-4' or '1-4,7', got '" + std::string(text.substr(0, 80)) + "'";
  auto number = [&](std::string_view s) {
    std::int64_t v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || p != s.data() + s.size() || v < 1)
      throw InputError(option, expected);
    return v;
  };
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item = text.substr(start, comma - start);
    const std::size_t dash = item.find('-');
    const std::int64_t lo = number(item.substr(0, dash));
    const std::int64_t hi = dash == std::string_view::npos ? lo : number(item.substr(dash + 1));
    if (hi < lo || hi - lo > 10'000'000) throw InputError(option, expected);
    for (std::int64_t t = lo; t <= hi; ++t) sel.trai.insert(t);
    start = comma + 1;
  }
  return sel;
}

std::vector<TransientRecord> read_tradb(const fs::path& path, const RecordSelection& selection) {
  const sql::Database db(path);
  const std::string& file = db.file();
  db.require_columns("tr_data", {"Time", "TRAI", "Chan", "ParamID", "Pretrigger", "SampleRate",
                                 "Samples", "DataFormat", "Data"});
  db.require_columns("tr_params", {"ID", "TR_mV"});
  const double tb = time_base(db, "tr_globalinfo");

  // The join is LEFT so a record whose ParamID names no parameter set is reported, not dropped.
  sql::Statement st(db,
                    "SELECT d.TRAI, d.Time, d.Chan, d.Pretrigger, d.SampleRate, d.Samples, "
                    "d.DataFormat, p.TR_mV, d.Data, d.ParamID FROM tr_data d LEFT JOIN tr_params p "
                    "ON p.ID = d.ParamID ORDER BY d.TRAI");
  std::vector<TransientRecord> out;
  std::size_t total = 0;
  std::int64_t previous = std::numeric_limits<std::int64_t>::min();
  while (st.step()) {
    if (st.is_null(0)) throw InputError(file, "tr_data row without a TRAI");
    const std::int64_t trai = st.integer(0);
    if (!selection.trai.empty() && !selection.trai.count(trai)) continue;
    const std::string where = record_where(file, trai);
    if (trai == previous) throw InputError(where, "duplicate TRAI");
    previous = trai;
    for (int c : {1, 2, 3, 4, 5, 6})
      if (st.is_null(c)) throw InputError(where, "NULL in a required column of tr_data");
    if (st.is_null(7))
      throw InputError(
          where, fmt::format("ParamID {} names no row of tr_params (no TR_mV)", st.integer(9)));
    TransientRecord r;
    r.trai = trai;
    r.time_s = static_cast<double>(st.integer(1)) / tb;
    const std::int64_t chan = st.integer(2), pre = st.integer(3), rate = st.integer(4),
                       samples = st.integer(5);
    r.data_format = static_cast<int>(std::clamp<std::int64_t>(st.integer(6), -1, 1000));
    r.tr_mv = st.real(7);
    if (chan < 0 || chan > 65535) throw InputError(where, "channel out of range");
    r.chan = static_cast<int>(chan);
    if (rate <= 0) throw InputError(where, fmt::format("SampleRate {} is not positive", rate));
    r.sample_rate_hz = static_cast<double>(rate);
    if (samples < 0) throw InputError(where, "negative Samples");
    if (pre < 0 || pre > samples)
      throw InputError(where, fmt::format("Pretrigger {} outside 0..Samples ({})", pre, samples));
    r.pretrigger = static_cast<std::size_t>(pre);
    if (!(r.tr_mv > 0.0) || !std::isfinite(r.tr_mv))
      throw InputError(where, fmt::format("TR_mV {} is not a positive scale", r.tr_mv));
    total += static_cast<std::size_t>(samples);
    if (total > selection.max_samples)
      throw InputError(where, fmt::format("the selected records hold more than {} samples "
                                          "(memory budget); select fewer with --trai",
                                          selection.max_samples));
    std::size_t bytes = 0;
    const unsigned char* blob = st.blob(8, bytes);
    const auto n = static_cast<std::size_t>(samples);
    std::vector<std::int16_t> ints;
    if (r.data_format == 0)
      ints = raw_int16(blob, bytes, n, where);
    else if (r.data_format == 2)
      ints = flac::decode(blob, bytes, n, where);
    else
      throw InputError(
          where, fmt::format("unknown DataFormat {} (expected 0 raw or 2 FLAC)", st.integer(6)));
    r.volts.resize(n);
    const double scale = r.tr_mv * 1e-3;
    for (std::size_t i = 0; i < n; ++i) r.volts[i] = static_cast<double>(ints[i]) * scale;
    out.push_back(std::move(r));
  }
  for (const std::int64_t t : selection.trai)
    if (std::none_of(out.begin(), out.end(), [&](const auto& r) { return r.trai == t; }))
      throw InputError(file, fmt::format("no transient record with TRAI {}", t));
  if (out.empty()) throw InputError(file, "no transient records");
  return out;
}

Record to_record(const TransientRecord& r) {
  return Record{channel_id(r.chan), r.start_s(), 1.0 / r.sample_rate_hz, r.time_s, r.volts};
}

std::vector<Hit> read_pridb_hits(const fs::path& path) {
  const sql::Database db(path);
  const std::string& file = db.file();
  db.require_columns("ae_data", {"SetID", "SetType", "Time", "Chan", "TRAI"});
  const double tb = time_base(db, "ae_globalinfo");
  const auto data_cols = db.columns("ae_data");
  const bool scaled = db.has_table("ae_params") && db.columns("ae_params").count("ADC_µV") &&
                      data_cols.count("ParamID");
  const std::string amp = data_cols.count("Amp") ? "d.Amp" : "NULL";
  const std::string thr = data_cols.count("Thr") ? "d.Thr" : "NULL";
  const std::string sql =
      scaled ? fmt::format(
                   "SELECT d.SetID, d.Time, d.Chan, d.TRAI, {}, {}, p.\"ADC_µV\" FROM "
                   "ae_data d LEFT JOIN ae_params p ON p.ID = d.ParamID WHERE d.SetType "
                   "= 2 ORDER BY d.Time, d.SetID",
                   amp, thr)
             : fmt::format(
                   "SELECT d.SetID, d.Time, d.Chan, d.TRAI, {}, {}, NULL FROM ae_data d "
                   "WHERE d.SetType = 2 ORDER BY d.Time, d.SetID",
                   amp, thr);
  sql::Statement st(db, sql);
  std::vector<Hit> hits;
  while (st.step()) {
    Hit h;
    h.set_id = st.integer(0);
    const std::string where = fmt::format("{}: ae_data SetID {}", file, h.set_id);
    if (st.is_null(1) || st.is_null(2)) throw InputError(where, "hit without Time or Chan");
    h.time_s = static_cast<double>(st.integer(1)) / tb;
    const std::int64_t chan = st.integer(2);
    if (chan < 0 || chan > 65535) throw InputError(where, "channel out of range");
    h.chan = static_cast<int>(chan);
    h.trai = st.is_null(3) ? 0 : st.integer(3);
    if (h.trai < 0) throw InputError(where, "negative TRAI");
    if (!st.is_null(6)) {
      const double uv = st.real(6) * 1e-6;
      if (!st.is_null(4)) h.amplitude_v = static_cast<double>(st.integer(4)) * uv;
      if (!st.is_null(5)) h.threshold_v = static_cast<double>(st.integer(5)) * uv;
    }
    hits.push_back(h);
  }
  if (hits.empty()) throw InputError(file, "no hits (ae_data rows with SetType 2)");
  return hits;
}

}  // namespace hvi::vallen
