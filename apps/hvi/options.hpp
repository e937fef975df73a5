#pragma once
// Small parsers for command-line values shared by the subcommands.
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "dsp/pickers.hpp"
#include "locate/option_bounds.hpp"
#include "sim/simulate.hpp"

namespace hvi::app {

// A finite number, else InputError naming the option.
double parse_number(const std::string& text, const std::string& option);
// "a,b" -> (a, b); finite numbers, else InputError naming the option.
std::pair<double, double> parse_pair(const std::string& text, const std::string& option);
// "a,b,c,d" -> 4 numbers, likewise.
std::vector<double> parse_list(const std::string& text, const std::string& option,
                               std::size_t count);
// A file-name-safe form of an id.
std::string file_stem(const std::string& id);

// CLI11 validators: a finite number (rejects nan and inf), and a thread count
// 0..1024 (0: all cores) so no OpenMP runtime is asked for 100000 threads.
CLI::Validator finite_number();
CLI::Validator thread_count();
// A finite number in [lo, hi] ((lo, hi] when lo_open), said as such when not
// (CLI::Range prints 1e-12 as 0.000000), in the words of locate::out_of_range.
CLI::Validator number_in(const locate::NumberRange& range);
CLI::Validator number_in(double lo, double hi, bool lo_open = false);
// A quality-1 pick's standard deviation (locate::kArrivalSigmaRange_s).
CLI::Validator arrival_sigma();

// --checkpoint-interval-s and --restart, as `hvi simulate` and `hvi run` take them.
void add_checkpoint_flags(CLI::App* cmd, double& interval_s, std::string& restart);

// A rank other than 0 of an MPI run of `hvi simulate` or `hvi run`: the same simulation, its
// share of the passes, nothing written or printed. Exit code as rank 0's: 130 when stopped.
int simulate_as_follower(const sim::Scene& scene, sim::SimulateOptions options);

// The picker flags every command that picks arrivals takes (pick, locate, events).
struct PickFlags {
  std::string method = "threshold-cfd";
  double pre_trigger_s = 0.0;
  std::string band;  // "LO,HI" in Hz
  double hit_factor = dsp::PickOptions{}.hit_factor;
};
void add_pick_flags(CLI::App* cmd, PickFlags& flags);
// The options the flags ask for (InputError naming the flag otherwise).
dsp::PickOptions pick_options(const PickFlags& flags, dsp::PickOptions base = {});

}  // namespace hvi::app
