#pragma once
// The images `hvi analyze` writes: amplitude spectra and Morlet scalograms with
// the plate's Rayleigh-Lamb group-velocity curves drawn as arrival-time curves
// (paper, Figures 5 and 6). Axes are in the units people read them in: kHz and
// microseconds.
#include <filesystem>
#include <string>
#include <vector>

#include "dsp/analysis.hpp"

namespace hvi::dsp {

struct SpectrumSeries {
  std::string label;
  const Spectrum* spectrum = nullptr;
};

// Amplitude spectra (each normalised to its own peak if normalise) up to f_max_hz.
void save_spectrum_png(const std::filesystem::path& path, const std::string& title,
                       const std::vector<SpectrumSeries>& series, double f_max_hz,
                       bool normalise = false);

// Scalogram magnitude (normalised to its largest reliable value), cone of
// influence dimmed, arrival-time curves overlaid, the pick marked.
void save_scalogram_png(const std::filesystem::path& path, const std::string& title,
                        const Scalogram& scalogram, const std::vector<ArrivalCurve>& curves,
                        std::optional<double> arrival_s);

}  // namespace hvi::dsp
