#pragma once
// What a person wants to know about a recorded or simulated wave trace: when
// the first wave arrived, where its energy sits in frequency, and what the
// time-frequency picture looks like next to the plate's Rayleigh-Lamb modes.
// For a gauge recorded on both faces the symmetric (S0 = (top+bottom)/2) and
// antisymmetric (A0 = (top-bottom)/2) halves are analysed as well (paper,
// section 2.2 and Figures 4-6).
//
// Contract:
//   arrival_s                  first-arrival pick (dsp/pickers.hpp), S0-screened
//                              for a split pair; empty when the channel is dead.
//                              The A0 half of a pair is picked after its S0
//                              leakage: noise from the S0 arrival to the earliest
//                              time A0 can arrive (a0_earliest_s: origin +
//                              distance / A0's fastest group velocity, when the
//                              plate and source are known; else the S0 arrival +
//                              screen_max_s), search after it. An A0 that cannot
//                              arrive before the record ends is "not arrived":
//                              no time, quality 0, and `note` says why.
//   peak_frequency_hz          maximum of the one-sided amplitude spectrum above
//                              f_min (parabolic interpolation)
//   energy_fraction_below_1mhz  sum of the energy spectral density below 1 MHz over
//                              the total (rectangular window: Parseval-exact)
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "dsp/dispersion.hpp"
#include "dsp/morlet.hpp"
#include "dsp/pickers.hpp"
#include "dsp/spectrum.hpp"

namespace hvi::dsp {

struct AnalysisOptions {
  PickOptions pick{.method = PickMethod::threshold_cfd, .screen_s0 = true};
  SpectrumOptions spectrum{.window = Window::rectangular};  // energy fractions stay Parseval-exact
  std::size_t spectrum_oversampling = 4;  // zero-pad to >= this many times the record length
  double spectrum_f_min_hz = 1e3;         // ignore DC leakage when finding the peak
  double scalogram_f_min_hz = 10e3;
  double scalogram_f_max_hz = 2e6;  // clipped to 0.45 of the sampling rate
  std::size_t scalogram_n_freq = 200;
  bool scalograms = true;
  // A long record's scalogram covers this many samples from shortly (1/8 of
  // them) before the first arrival, so a 20 ms record does not need gigabytes.
  std::size_t scalogram_max_samples = 32768;
  std::map<std::string, double> a0_earliest_s;  // per gauge id
};

struct ChannelAnalysis {
  std::string id;
  std::optional<double> arrival_s;
  double pick_quality = 0.0;
  double peak_frequency_hz = 0.0;
  double energy_fraction_below_1mhz = 0.0;
  double rms = 0.0;
  double peak_abs = 0.0;
  Spectrum spectrum;
  Scalogram scalogram;  // empty when options.scalograms is false
  std::string note;     // why there is no arrival, when the physics says so
};

// One entry per gauge: a single-face channel, or a split pair with S0 and A0.
struct GaugeAnalysis {
  std::string id;
  ChannelAnalysis raw;  // the channel itself, or the top face of a split pair
  std::optional<ChannelAnalysis> s0, a0;
  std::vector<std::string> channels;  // trace ids that fed this gauge
};

struct Analysis {
  double t0_s = 0.0;
  double dt_s = 0.0;
  std::vector<GaugeAnalysis> gauges;
};

ChannelAnalysis analyze_channel(const Trace& trace, double t0_s, double dt_s,
                                const AnalysisOptions& options);
Analysis analyze(const TraceSet& traces, const AnalysisOptions& options = {});

// The arrival time of a mode's packet of frequency f at distance r from a source
// that fired at origin_s: origin_s + r / group_velocity(mode, f). Used to draw
// dispersion curves on a scalogram.
struct ArrivalCurve {
  std::string mode;
  std::vector<double> f_hz;
  std::vector<double> t_s;
};
std::vector<ArrivalCurve> arrival_curves(const DispersionCurves& curves, double distance_m,
                                         double origin_s, const std::vector<std::string>& modes);

}  // namespace hvi::dsp
