// Writers of .tradb / .pridb in the layout the readers accept (tests, examples).
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "vallen/flac.hpp"
#include "vallen/sqlite.hpp"
#include "vallen/vallen.hpp"

namespace hvi::vallen {

namespace fs = std::filesystem;

namespace {

std::int64_t ticks(double seconds, double time_base_hz) {
  return static_cast<std::int64_t>(std::llround(seconds * time_base_hz));
}

std::vector<std::int16_t> quantise(const TransientRecord& r) {
  std::vector<std::int16_t> out(r.volts.size());
  const double step = r.tr_mv * 1e-3;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double q = std::round(r.volts[i] / step);
    if (!(std::abs(q) <= std::numeric_limits<std::int16_t>::max()))
      throw InputError(
          fmt::format("TRAI {}", r.trai),
          fmt::format("sample {} = {} V does not fit int16 steps of {} V", i, r.volts[i], step));
    out[i] = static_cast<std::int16_t>(q);
  }
  return out;
}

void write_global(const sql::Database& db, const std::string& table, double time_base_hz,
                  std::size_t sets) {
  db.exec("CREATE TABLE " + table + "(Key UNIQUE, Value)");
  db.exec(
      fmt::format("INSERT INTO {} VALUES ('Version', 1), ('FileStatus', 0), "
                  "('TimeBase', {}), ('ValidSets', {})",
                  table, static_cast<std::int64_t>(time_base_hz), sets));
}

}  // namespace

void write_tradb(const fs::path& path, const std::vector<TransientRecord>& records,
                 double time_base_hz) {
  io::write_atomically(path, [&](const fs::path& tmp) {
    sql::Database db(tmp, true);
    db.exec("BEGIN");
    write_global(db, "tr_globalinfo", time_base_hz, records.size());
    db.exec(
        "CREATE TABLE tr_data (\"SetID\" INTEGER PRIMARY KEY, \"Time\" INT, \"TRAI\" INT, "
        "\"Status\" INT, \"ParamID\" INT, \"Chan\" INT, \"Pretrigger\" INT, \"Thr\" INT, "
        "\"SampleRate\" INT, \"Samples\" INT, \"DataFormat\" INT, \"Data\" BLOB)");
    db.exec(
        "CREATE TABLE tr_params (\"ID\" INTEGER PRIMARY KEY, \"SetupID\" INT, \"Chan\" INT, "
        "\"ADC_µV\" REAL, \"TR_mV\" REAL)");
    sql::Statement params(db, "INSERT INTO tr_params VALUES (?, 1, ?, ?, ?)");
    sql::Statement data(db, "INSERT INTO tr_data VALUES (NULL, ?, ?, 0, ?, ?, ?, 0, ?, ?, ?, ?)");
    std::int64_t param_id = 0;
    for (const auto& r : records) {
      params.reset();
      params.bind(1, ++param_id);
      params.bind(2, static_cast<std::int64_t>(r.chan));
      params.bind(3, r.tr_mv * 1e3 / 2.0);
      params.bind(4, r.tr_mv);
      params.step();
      const std::vector<std::int16_t> ints = quantise(r);
      std::vector<unsigned char> blob;
      if (r.data_format == 2) {
        blob = flac::encode(ints, static_cast<unsigned>(r.sample_rate_hz));
      } else {
        for (const std::int16_t v : ints) {
          const auto u = static_cast<std::uint16_t>(v);
          blob.push_back(static_cast<unsigned char>(u & 0xff));
          blob.push_back(static_cast<unsigned char>(u >> 8));
        }
      }
      data.reset();
      data.bind(1, ticks(r.time_s, time_base_hz));
      data.bind(2, r.trai);
      data.bind(3, param_id);
      data.bind(4, static_cast<std::int64_t>(r.chan));
      data.bind(5, static_cast<std::int64_t>(r.pretrigger));
      data.bind(6, static_cast<std::int64_t>(std::llround(r.sample_rate_hz)));
      data.bind(7, static_cast<std::int64_t>(ints.size()));
      data.bind(8, static_cast<std::int64_t>(r.data_format));
      data.bind(9, blob.data(), blob.size());
      data.step();
    }
    db.exec("COMMIT");
  });
}

void write_pridb(const fs::path& path, const std::vector<Hit>& hits, double time_base_hz) {
  io::write_atomically(path, [&](const fs::path& tmp) {
    sql::Database db(tmp, true);
    db.exec("BEGIN");
    write_global(db, "ae_globalinfo", time_base_hz, hits.size());
    db.exec(
        "CREATE TABLE ae_data (\"SetID\" INTEGER PRIMARY KEY, \"SetType\" INT, \"Time\" INT, "
        "\"Chan\" INT, \"Status\" INT, \"ParamID\" INT, \"Thr\" INT, \"Amp\" INT, \"TRAI\" INT)");
    db.exec(
        "CREATE TABLE ae_params (\"ID\" INTEGER PRIMARY KEY, \"SetupID\" INT, \"Chan\" INT, "
        "\"ADC_µV\" REAL)");
    // One parameter set with a 1 uV ADC step, so amplitudes round to microvolts.
    db.exec("INSERT INTO ae_params VALUES (1, 1, 0, 1.0)");
    sql::Statement st(db, "INSERT INTO ae_data VALUES (?, 2, ?, ?, 0, 1, ?, ?, ?)");
    std::int64_t set_id = 0;
    for (const auto& h : hits) {
      st.reset();
      st.bind(1, h.set_id > 0 ? h.set_id : ++set_id);
      set_id = std::max(set_id, h.set_id);
      st.bind(2, ticks(h.time_s, time_base_hz));
      st.bind(3, static_cast<std::int64_t>(h.chan));
      if (h.threshold_v)
        st.bind(4, static_cast<std::int64_t>(std::llround(*h.threshold_v * 1e6)));
      else
        st.bind_null(4);
      if (h.amplitude_v)
        st.bind(5, static_cast<std::int64_t>(std::llround(*h.amplitude_v * 1e6)));
      else
        st.bind_null(5);
      if (h.trai > 0)
        st.bind(6, h.trai);
      else
        st.bind_null(6);
      st.step();
    }
    db.exec("COMMIT");
  });
}

}  // namespace hvi::vallen
