// hvi pick: first-arrival (S0 onset) picks of a trace set, written as the
// arrivals CSV of DESIGN.md (id,arrival_s,quality; empty arrival_s = no pick).
// Two-face gauges are split and picked on their S0 half (dsp/mode_split.hpp).
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "apps/hvi/commands.hpp"
#include "apps/hvi/inputs.hpp"
#include "apps/hvi/options.hpp"
#include "core/io.hpp"
#include "dsp/pickers.hpp"

namespace hvi::app {

namespace {

struct PickArgs {
  std::vector<std::string> traces;
  std::string trai;
  PickFlags flags;
  bool screen_s0 = false;
  dsp::PickOptions options;
  std::string out;
};

}  // namespace

Runner add_pick(CLI::App& app) {
  auto args = std::make_shared<PickArgs>();
  CLI::App* cmd = app.add_subcommand(
      "pick", "First-arrival (S0) times of each channel, with a quality in [0,1]");
  cmd->add_option("TRACES", args->traces,
                  "traces file(s): .csv, .h5/.hdf5 (hvi traces or a simulation's gauges.h5), or "
                  "a Vallen .tradb; several CSV/HDF5 files must share one time base")
      ->required();
  cmd->add_option("--trai", args->trai, "Vallen .tradb: the records to read, e.g. 1-4 or 2,5");
  add_pick_flags(cmd, args->flags);
  cmd->add_flag("--screen-s0", args->screen_s0,
                "keep only the first-arrival packet before picking (paper, section 4.2)");
  dsp::PickOptions& o = args->options;
  cmd->add_option("--threshold-factor", o.threshold_factor,
                  "threshold picker: multiple of the pre-trigger noise RMS")
      ->capture_default_str()
      ->check(number_in(1e-3, 1e6));
  // Windows between a nanosecond and a second; ratios and factors above 1.
  cmd->add_option("--sta", o.sta_s, "short-term window in s")
      ->capture_default_str()
      ->check(number_in(1e-9, 1.0));
  cmd->add_option("--lta", o.lta_s, "long-term window in s")
      ->capture_default_str()
      ->check(number_in(1e-9, 10.0));
  cmd->add_option("--trigger-ratio", o.trigger_ratio, "STA/LTA trigger ratio")
      ->capture_default_str()
      ->check(number_in(1.0, 1e6));
  cmd->add_option("--aic-window", o.aic_window_s, "AIC/Hinkley window around the trigger in s")
      ->capture_default_str()
      ->check(number_in(1e-9, 1.0));
  cmd->add_option("--min-quality", o.min_quality, "drop picks below this quality")
      ->capture_default_str()
      ->check(number_in(0.0, 1.0));
  cmd->add_option("--out", args->out, "output arrivals CSV (id,arrival_s,quality)")->required();

  return [args] {
    dsp::PickOptions options = pick_options(args->flags, args->options);  // InputError -> exit 2
    options.screen_s0 = args->screen_s0;
    const TraceSet traces = load_traces(args->traces, args->trai);
    const auto arrivals = dsp::pick_arrivals(traces, options);
    io::write_arrivals(args->out, arrivals);
    std::size_t picked = 0;
    for (const auto& a : arrivals) picked += a.arrival_s ? 1 : 0;
    fmt::print("hvi pick: {} of {} channels picked ({}) -> {}\n", picked, arrivals.size(),
               dsp::to_string(options.method), args->out);
    return 0;
  };
}

}  // namespace hvi::app
