#include "apps/hvi/options.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "core/error.hpp"

namespace hvi::app {

double parse_number(const std::string& text, const std::string& option) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v))
    throw InputError(option, "'" + text + "' is not a finite number");
  return v;
}

std::vector<double> parse_list(const std::string& text, const std::string& option,
                               std::size_t count) {
  const std::string expected =
      "expected " + std::to_string(count) + " comma-separated finite numbers, got '" + text + "'";
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    const std::string cell =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    try {
      values.push_back(parse_number(cell, option));
    } catch (const InputError&) {
      throw InputError(option, expected);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() != count) throw InputError(option, expected);
  return values;
}

std::pair<double, double> parse_pair(const std::string& text, const std::string& option) {
  const auto v = parse_list(text, option, 2);
  return {v[0], v[1]};
}

std::string file_stem(const std::string& id) {
  std::string s = id;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return s.empty() ? "trace" : s;
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) {
        double v = 0.0;
        const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || p != text.data() + text.size() || !std::isfinite(v))
          return std::string("expected a finite number, got '") + text.substr(0, 40) + "'";
        return std::string();
      },
      "FINITE");
}

CLI::Validator number_in(const locate::NumberRange& range) {
  return CLI::Validator(
      [=](std::string& text) {
        double v = 0.0;
        const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || p != text.data() + text.size() || !range.contains(v))
          return locate::out_of_range(range, "'" + text.substr(0, 40) + "'");
        return std::string();
      },
      fmt::format("{}{:g},{:g}]", range.lo_open ? "(" : "[", range.lo, range.hi));
}

CLI::Validator number_in(double lo, double hi, bool lo_open) {
  return number_in(locate::NumberRange{lo, hi, lo_open});
}

CLI::Validator arrival_sigma() {
  return number_in(locate::kArrivalSigmaRange_s);
}

CLI::Validator thread_count() {
  return CLI::Range(0, 1024).description("0..1024 (0: all cores)");
}

void add_pick_flags(CLI::App* cmd, PickFlags& f) {
  cmd->add_option("--method", f.method,
                  "picker: threshold-cfd (hardware-style threshold crossing, timed at half the "
                  "first lobe's peak), threshold-aic, threshold, sta-lta, aic or hinkley")
      ->capture_default_str();
  cmd->add_option("--pre-trigger", f.pre_trigger_s,
                  "noise-only lead-in in s (default: the record's stated pre-trigger, else its "
                  "quiet leading stretch)")
      ->check(finite_number());
  cmd->add_option("--band", f.band, "zero-phase Butterworth band-pass LO,HI in Hz before picking");
  cmd->add_option("--hit-factor", f.hit_factor,
                  "threshold-cfd/-aic detection level in noise RMS (a hardware hit threshold)")
      ->capture_default_str()
      ->check(finite_number());
}

dsp::PickOptions pick_options(const PickFlags& f, dsp::PickOptions o) {
  o.method = dsp::parse_pick_method(f.method);
  if (!std::isfinite(f.pre_trigger_s) || f.pre_trigger_s < 0.0 || f.pre_trigger_s > 10.0)
    throw InputError("--pre-trigger", "expected a duration in [0, 10] s");
  o.pre_trigger_s = f.pre_trigger_s;
  if (!f.band.empty()) {
    const auto band = parse_pair(f.band, "--band");
    if (!(band.first > 0.0) || !(band.second > band.first))
      throw InputError("--band", "expected 0 < LO < HI (Hz)");
    o.band_hz = band;
  }
  if (!std::isfinite(f.hit_factor) || !(f.hit_factor >= 1.0) || f.hit_factor > 1e6)
    throw InputError("--hit-factor", "expected a factor in [1, 1e6]");
  o.hit_factor = f.hit_factor;
  return o;
}

void add_checkpoint_flags(CLI::App* cmd, double& interval_s, std::string& restart) {
  cmd->add_option("--checkpoint-interval-s", interval_s,
                  "write OUT/checkpoint.h5 every T s of wall time (^C and SIGTERM always write it)")
      ->check(number_in(0.0, 1e7));
  cmd->add_option("--restart", restart,
                  "continue the run a checkpoint holds (same scene and --set; into the --out it "
                  "was written in)");
}

int simulate_as_follower(const sim::Scene& scene, sim::SimulateOptions options) {
  sim::InterruptGuard interrupt;
  options.out_dir.clear();
  options.progress = false;
  options.stop = interrupt.flag();
  const sim::SimulationSummary s = sim::simulate(scene, options);
  return s.interrupted ? (interrupt.requested() ? interrupt.exit_code() : 130) : 0;
}

}  // namespace hvi::app
