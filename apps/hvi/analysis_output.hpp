#pragma once
// Writes what `hvi analyze` writes (analysis.json, waveforms.png and the
// spectrum and scalogram PNGs) for a trace set; shared by `hvi analyze` and
// `hvi run`.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/types.hpp"
#include "dsp/analysis.hpp"

namespace hvi::app {

struct AnalysisRequest {
  std::string source_label;             // shown in analysis.json
  std::optional<std::string> material;  // plate material name, for the dispersion curves
  double thickness_m = 0.0;
  std::map<std::string, double> distance_m;  // per gauge id: source distance
  std::optional<double> distance_all_m;      // or one distance for every gauge
  double origin_s = 0.0;                     // time the source fired
  std::string unit;                          // of the samples: "strain", "V"; empty: not stated
  bool log_amplitude = false;                // spectra on a log amplitude axis
  dsp::AnalysisOptions options;
};

// Returns the analysis.json content it wrote to out/analysis.json. With
// first_arrivals, also the first-arrival pick of each gauge (S0 half of a pair),
// one per dsp::first_arrival_channels channel in that order: what
// dsp::pick_arrivals(traces, request.options.pick) returns, so `hvi run`
// locates with the picks the analysis shows without picking again.
nlohmann::json write_analysis(const TraceSet& traces, const AnalysisRequest& request,
                              const std::filesystem::path& out,
                              std::vector<Arrival>* first_arrivals = nullptr);

}  // namespace hvi::app
