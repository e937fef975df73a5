// hvi pick: first-arrival (S0 onset) picks of a trace set, written as the
// arrivals CSV of DESIGN.md (id,arrival_s,quality; empty arrival_s = no pick).
// Two-face gauges are split and picked on their S0 half (dsp/mode_split.hpp).
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "apps/hvi/commands.hpp"
#include "core/io.hpp"
#include "dsp/pickers.hpp"

namespace hvi::app {

namespace {

struct PickArgs {
  std::vector<std::string> traces;
  std::string method = "aic";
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
                  "traces file(s) (.csv, or .h5/.hdf5); several files must share one time base")
      ->required();
  cmd->add_option("--method", args->method, "aic, sta-lta, threshold or hinkley")
      ->capture_default_str();
  cmd->add_flag("--screen-s0", args->screen_s0,
                "keep only the first-arrival packet before picking (paper, section 4.2)");
  dsp::PickOptions& o = args->options;
  cmd->add_option("--pre-trigger", o.pre_trigger_s,
                  "noise-only lead-in in s (0: first 10% of the record)")
      ->capture_default_str();
  cmd->add_option("--threshold-factor", o.threshold_factor,
                  "threshold picker: multiple of the pre-trigger noise RMS")
      ->capture_default_str();
  cmd->add_option("--sta", o.sta_s, "short-term window in s")->capture_default_str();
  cmd->add_option("--lta", o.lta_s, "long-term window in s")->capture_default_str();
  cmd->add_option("--trigger-ratio", o.trigger_ratio, "STA/LTA trigger ratio")
      ->capture_default_str();
  cmd->add_option("--aic-window", o.aic_window_s, "AIC/Hinkley window around the trigger in s")
      ->capture_default_str();
  cmd->add_option("--min-quality", o.min_quality, "drop picks below this quality")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output arrivals CSV (id,arrival_s,quality)")->required();

  return [args] {
    dsp::PickOptions options = args->options;
    options.method = dsp::parse_pick_method(args->method);  // InputError -> exit 2
    options.screen_s0 = args->screen_s0;
    const TraceSet traces = io::read_traces(
        std::vector<std::filesystem::path>(args->traces.begin(), args->traces.end()));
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
