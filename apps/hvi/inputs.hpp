#pragma once
// What the subcommands accept as TRACES and SENSORS, in one place:
//   TRACES  .csv | .h5/.hdf5 (hvi traces, or the simulator's gauges.h5) |
//           .tradb (Vallen transient records; `trai` selects records, e.g. "1-4")
//   SENSORS .csv (id,y_m,z_m) | .vaex (VisualAE setup) | gauges.h5 (the gauges' positions)
// A Vallen file's sensors default to the .vaex of the same name beside it.
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace hvi::app {

bool has_suffix(const std::string& path, const char* ext);  // case-insensitive

TraceSet load_traces(const std::string& path, const std::string& trai = {});
TraceSet load_traces(const std::vector<std::string>& paths, const std::string& trai = {});
std::vector<Sensor> load_sensors(const std::string& path);

// "<dir>/<stem><ext>" beside `path` when that file exists.
std::optional<std::string> companion(const std::string& path, const char* ext);

// Sensors for TRACES: --sensors when given, else the .vaex beside a Vallen
// file, else InputError naming `option`.
std::vector<Sensor> sensors_for(const std::string& sensors_option, const std::string& traces,
                                const std::string& option, std::string* used = nullptr);

// The unit of the samples as far as the file says: "V" for a Vallen .tradb
// (the reader scales to volts), "strain" for a simulation's gauges.h5, else
// empty (a traces CSV or HDF5 does not state it).
std::string sample_unit(const std::string& traces_path);

}  // namespace hvi::app
