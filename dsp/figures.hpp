#pragma once
// The images `hvi analyze` writes: amplitude spectra and Morlet scalograms with
// the plate's Rayleigh-Lamb group-velocity curves drawn as arrival-time curves
// (paper, Figures 5 and 6). Axes are in the units people read them in: kHz and
// microseconds.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dsp/analysis.hpp"

namespace hvi::dsp {

struct SpectrumSeries {
  std::string label;
  const Spectrum* spectrum = nullptr;
};

struct SpectrumStyle {
  std::string unit;  // of the samples ("strain", "V"); empty: not stated
  // Four decades below the peak, so A0 shows next to S0. Also chosen on its own
  // when one series peaks below 5 % of another (it would be a flat line).
  bool log_amplitude = false;
  bool normalise = false;  // each series to its own peak
};

// Amplitude spectra up to f_max_hz, on a log frequency axis.
void save_spectrum_png(const std::filesystem::path& path, const std::string& title,
                       const std::vector<SpectrumSeries>& series, double f_max_hz,
                       const SpectrumStyle& style = {});

// Scalogram magnitude (normalised to its largest reliable value), cone of
// influence dimmed, arrival-time curves overlaid, the pick marked.
// caption: a line under the title (e.g. why a mode is not in the picture).
void save_scalogram_png(const std::filesystem::path& path, const std::string& title,
                        const Scalogram& scalogram, const std::vector<ArrivalCurve>& curves,
                        std::optional<double> arrival_s, const std::string& caption = {});

// A record section: one trace per sensor, time in microseconds, each trace
// scaled to its own peak in the window. With every distance known the traces
// sit at their source distance (mm) and each straight line t = origin + d / v
// (a mode's fastest group velocity, or the located speed) is drawn across them;
// otherwise they are stacked in order. Picks are marked on their trace. A long
// record (20 ms of ringing) is shown from shortly before the first pick to past
// the last arrival line, drawn as a per-pixel min/max envelope.
struct SectionTrace {
  std::string label;
  const std::vector<double>* samples = nullptr;
  std::optional<double> distance_m;
  std::optional<double> pick_s;
};
struct SectionLine {
  std::string label;  // "S0", "A0", "located speed"
  double speed_m_s = 0.0;
};
struct SectionOptions {
  std::string title;
  std::string unit;  // shown in the caption
  double origin_s = 0.0;
  std::vector<SectionLine> lines;
};
void save_record_section_png(const std::filesystem::path& path, double t0_s, double dt_s,
                             const std::vector<SectionTrace>& traces,
                             const SectionOptions& options);

}  // namespace hvi::dsp
