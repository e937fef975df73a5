// hvi convert: any TRACES format (CSV, HDF5, a simulation's gauges.h5, a Vallen
// .tradb) to a traces CSV or HDF5, by the output's extension. A record's stated
// trigger survives in HDF5 (the trigger_s attribute); CSV has no place for it.
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "apps/hvi/commands.hpp"
#include "apps/hvi/inputs.hpp"
#include "core/error.hpp"
#include "core/io.hpp"

namespace hvi::app {

namespace {

struct ConvertArgs {
  std::string in, out, trai;
};

}  // namespace

Runner add_convert(CLI::App& app) {
  auto a = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand(
      "convert", "Convert traces (.csv, .h5, gauges.h5, Vallen .tradb) to a traces CSV or HDF5");
  cmd->add_option("IN", a->in, "input traces")->required();
  cmd->add_option("--trai", a->trai, "Vallen .tradb: the records to read, e.g. 1-4");
  cmd->add_option("--out", a->out, "output file: .csv, or .h5/.hdf5")->required();
  return [a] {
    const bool h5 = has_suffix(a->out, ".h5") || has_suffix(a->out, ".hdf5");
    if (!h5 && !has_suffix(a->out, ".csv"))
      throw InputError("--out", "expected a .csv, .h5 or .hdf5 file name, got '" + a->out + "'");
    std::error_code ec;
    if (std::filesystem::is_directory(a->out, ec))
      throw InputError("--out", "'" + a->out + "' is a directory");
    if (std::filesystem::exists(a->in, ec) && std::filesystem::exists(a->out, ec) &&
        std::filesystem::equivalent(a->in, a->out, ec))
      throw InputError("--out", "is the input file");
    const TraceSet traces = load_traces(a->in, a->trai);
    io::write_traces(a->out, traces);
    fmt::print("hvi convert: {} channels x {} samples at {:.6g} Hz, t0 = {:.9g} s -> {}\n",
               traces.traces.size(), traces.samples(), 1.0 / traces.dt_s, traces.t0_s, a->out);
    return 0;
  };
}

}  // namespace hvi::app
