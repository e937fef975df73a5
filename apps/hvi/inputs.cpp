#include "apps/hvi/inputs.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/error.hpp"
#include "core/io.hpp"
#include "dsp/records.hpp"
#include "vallen/vallen.hpp"

namespace hvi::app {

namespace fs = std::filesystem;

bool has_suffix(const std::string& path, const char* ext) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ext;
}

TraceSet load_traces(const std::string& path, const std::string& trai) {
  if (has_suffix(path, ".tradb")) {
    const vallen::RecordSelection sel =
        trai.empty() ? vallen::RecordSelection{} : vallen::parse_trai_list(trai, "--trai");
    std::vector<Record> records;
    for (const auto& r : vallen::read_tradb(path, sel)) records.push_back(vallen::to_record(r));
    try {
      return dsp::assemble_records(records);
    } catch (const InputError& e) {
      throw InputError(path, e.what());
    }
  }
  if (!trai.empty()) throw InputError("--trai", "selects records of a .tradb file only");
  return io::read_traces(path);
}

TraceSet load_traces(const std::vector<std::string>& paths, const std::string& trai) {
  if (paths.size() == 1) return load_traces(paths.front(), trai);
  if (std::any_of(paths.begin(), paths.end(),
                  [](const auto& p) { return has_suffix(p, ".tradb"); }))
    throw InputError(paths.front(), "give one .tradb file (it holds every channel)");
  return io::read_traces(std::vector<fs::path>(paths.begin(), paths.end()));
}

std::vector<Sensor> load_sensors(const std::string& path) {
  if (has_suffix(path, ".vaex")) return vallen::read_vaex_sensors(path);
  if (has_suffix(path, ".h5") || has_suffix(path, ".hdf5")) return io::read_gauge_sensors_h5(path);
  return io::read_sensors(path);
}

std::optional<std::string> companion(const std::string& path, const char* ext) {
  fs::path p(path);
  p.replace_extension(ext);
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) return p.string();
  return std::nullopt;
}

std::vector<Sensor> sensors_for(const std::string& sensors_option, const std::string& traces,
                                const std::string& option, std::string* used) {
  std::string path = sensors_option;
  if (path.empty()) {
    const bool vallen = has_suffix(traces, ".tradb") || has_suffix(traces, ".pridb");
    const auto vaex = vallen ? companion(traces, ".vaex") : std::nullopt;
    if (!vaex)
      throw InputError(option, vallen ? "no .vaex setup beside " + traces +
                                            ": give the sensor positions (CSV id,y_m,z_m or .vaex)"
                                      : "is required (CSV id,y_m,z_m or a .vaex setup)");
    path = *vaex;
  }
  if (used) *used = path;
  return load_sensors(path);
}

std::string sample_unit(const std::string& traces_path) {
  if (has_suffix(traces_path, ".tradb")) return "V";
  if (fs::path(traces_path).filename() == "gauges.h5") return "strain";
  return {};
}

}  // namespace hvi::app
