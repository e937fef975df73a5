#pragma once
// Readers for Vallen AMSY / VisualAE acquisition files (.tradb, .pridb, .vaex).
//
// Why: measured AE tests arrive in the acquisition system's own files. Read
// directly, a record keeps what a CSV export loses: the length of its
// pre-trigger (noise only, so the picker knows where the noise is), its sample
// rate and ADC scaling, and its absolute time, which groups hits into events.
//
// Contract (the layout vallenae and VisualAE use; each file is SQLite 3):
//   .tradb  tr_data(SetID, Time, TRAI, Chan, ParamID, Pretrigger, SampleRate,
//           Samples, DataFormat, Data) joined to tr_params(ID, TR_mV) on
//           ParamID; TimeBase (ticks per second) from tr_globalinfo.
//           Data holds `Samples` int16: DataFormat 0 little-endian raw,
//           2 a FLAC stream (mono, 16 bit; the rate in its header is ignored).
//           volts_i = int16_i * TR_mV * 1e-3;
//           t_i = Time / TimeBase + (i - Pretrigger) / SampleRate,
//           so the hardware trigger (the hit) is at sample Pretrigger.
//   .pridb  hits are ae_data rows with SetType 2: time = Time / TimeBase
//           (ae_globalinfo), channel Chan, transient record TRAI (0 or NULL:
//           none); Amp and Thr in volts via ae_params.ADC_µV (x 1e-6) when
//           the column exists.
//   .vaex   VisualAE setup (XML): sensor positions from the first location
//           group's <ChannelPos Chan X Y> in metres, as Sensor{"ch<Chan>", X, Y}.
// Channel c is named channel_id(c) = "ch<c>" everywhere (traces, sensors, hits).
//
// Every defect is an InputError naming the file and what is wrong: not SQLite,
// a missing table or column, no TimeBase, an unknown DataFormat, a truncated
// or undecodable blob, a sample count that differs from `Samples`, a record
// larger than the memory budget, a non-positive rate, a duplicate TRAI.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"

namespace hvi::vallen {

std::string channel_id(int chan);

// Which transient records to read: every one when `trai` is empty.
struct RecordSelection {
  std::set<std::int64_t> trai;
  // Refuse to decode more than this many samples in all (8 bytes each in memory).
  std::size_t max_samples = std::size_t{1} << 27;
};

// "3", "1-4,7", "2,5-6": InputError(option) otherwise.
RecordSelection parse_trai_list(std::string_view text, const std::string& option);

struct TransientRecord {
  std::int64_t trai = 0;
  int chan = 0;
  double time_s = 0.0;         // trigger (hit) time, Time / TimeBase
  std::size_t pretrigger = 0;  // samples before the trigger
  double sample_rate_hz = 0.0;
  int data_format = 0;
  double tr_mv = 0.0;
  std::vector<double> volts;

  double start_s() const { return time_s - static_cast<double>(pretrigger) / sample_rate_hz; }
};

// Records in TRAI order. InputError if a selected TRAI is absent.
std::vector<TransientRecord> read_tradb(const std::filesystem::path& path,
                                        const RecordSelection& selection = {});

// The record as a uniformly sampled channel: id channel_id(chan), t0 = start_s(),
// trigger_s = time_s.
Record to_record(const TransientRecord& record);

struct Hit {
  std::int64_t set_id = 0;
  double time_s = 0.0;
  int chan = 0;
  std::int64_t trai = 0;  // 0: no transient record
  std::optional<double> amplitude_v, threshold_v;
};

// Hits (SetType 2) in time order.
std::vector<Hit> read_pridb_hits(const std::filesystem::path& path);

// Sensor positions of a VisualAE setup; InputError if it has none.
std::vector<Sensor> read_vaex_sensors(const std::filesystem::path& path);

// Writers, for tests and example files: the same layout the readers accept.
// data_format 0 (raw int16) or 2 (FLAC); samples are quantised to int16 steps
// of tr_mv * 1e-3 V (InputError if a sample does not fit in int16).
void write_tradb(const std::filesystem::path& path, const std::vector<TransientRecord>& records,
                 double time_base_hz = 1e7);
void write_pridb(const std::filesystem::path& path, const std::vector<Hit>& hits,
                 double time_base_hz = 1e7);

}  // namespace hvi::vallen
