#pragma once
// Readers and writers for the file formats of DESIGN.md. Every reader rejects
// bad input with an InputError naming the file and line: empty files, wrong
// headers, ragged rows, non-numeric cells, NaN/Inf, non-uniform time columns,
// duplicate ids. Every writer writes to a temporary name and renames, so an
// interrupted or failed write leaves no half-written file.
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace hvi::io {

std::vector<Sensor> read_sensors(const std::filesystem::path& path);
// The gauge positions of a simulator gauges.h5 (/sensors/<id>, attributes y_m,
// z_m); parsed in a child process like read_traces_h5.
std::vector<Sensor> read_gauge_sensors_h5(const std::filesystem::path& path);
std::vector<Sensor> read_gauge_sensors_h5_in_process(const std::filesystem::path& path);
void write_sensors(const std::filesystem::path& path, const std::vector<Sensor>& sensors);

// Traces by extension: .h5/.hdf5 (layout in README) or CSV otherwise.
TraceSet read_traces(const std::filesystem::path& path);
void write_traces(const std::filesystem::path& path, const TraceSet& traces);
// Several files recorded together (e.g. one per acquisition card): they must share
// the sampling rate, start time and length; a mismatch (a 1 MHz file beside a 2 MHz
// one) is an InputError naming both files. Ids must be unique across files.
TraceSet read_traces(const std::vector<std::filesystem::path>& paths);
TraceSet read_traces_csv(const std::filesystem::path& path);
void write_traces_csv(const std::filesystem::path& path, const TraceSet& traces);
// HDF5 is parsed in a child process, so a file that crashes the HDF5 library is
// an InputError too; _in_process is the same reader without that (the fuzz
// target's, so a crash there is seen and fixed).
TraceSet read_traces_h5(const std::filesystem::path& path);
TraceSet read_traces_h5_in_process(const std::filesystem::path& path);
void write_traces_h5(const std::filesystem::path& path, const TraceSet& traces);

// Every trace id (with a ".top"/".bottom" suffix removed) must name a sensor.
void check_traces_match_sensors(const TraceSet& traces, const std::vector<Sensor>& sensors,
                                const std::filesystem::path& traces_path);

// arrival_s is empty for a channel with no pick (its quality must then be 0).
std::vector<Arrival> read_arrivals(const std::filesystem::path& path);
void write_arrivals(const std::filesystem::path& path, const std::vector<Arrival>& arrivals);

// Ids name CSV columns, HDF5 datasets (/traces/<id>) and output files: not
// empty, at most 256 bytes, not "." or "..", no '/', ',', '"' or control
// character. An InputError for `where` otherwise.
void check_id(const std::string& id, const std::string& where);

// The gauge id of a trace id: "s1.top" -> "s1", "s1" -> "s1".
std::string gauge_id(const std::string& trace_id);

}  // namespace hvi::io
