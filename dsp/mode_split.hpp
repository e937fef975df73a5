#pragma once
// Symmetric / antisymmetric mode split of a gauge recorded on both faces.
//
// Why: at a through-thickness pair of points the S0 (symmetric) motion is the
// same on both faces and the A0 (antisymmetric, flexural) motion has opposite
// sign, so the in-plane strains separate exactly (paper, Figure 4):
//     S0 = (top + bottom) / 2,   A0 = (top - bottom) / 2.
// The first arrival is carried by S0, so the pickers work on the S0 half; the
// split also halves the uncorrelated noise power.
//
// Contract: trace ids "<gauge>.top" and "<gauge>.bottom" (hvi::io::gauge_id)
// form a pair; both must exist for a split. Channels keep the TraceSet's time
// base. A trace that is neither ".top" nor ".bottom", or a ".top" without its
// ".bottom" (a single-face measurement), is passed through unchanged under its
// gauge id by first_arrival_channels; a lone ".bottom" likewise. Output order
// follows the first appearance of each gauge in the input.
#include <string>
#include <vector>

#include "core/types.hpp"

namespace hvi::dsp {

struct ModePair {
  std::string id;  // gauge id
  Trace s0;        // id "<gauge>.S0"
  Trace a0;        // id "<gauge>.A0"
};

// Every gauge with both faces; InputError if the two faces differ in length.
std::vector<ModePair> split_modes(const TraceSet& traces);

// One channel per gauge (id = gauge id): the S0 half of a split pair, the raw
// trace otherwise. InputError if two unpaired traces map to the same gauge id.
TraceSet first_arrival_channels(const TraceSet& traces);

}  // namespace hvi::dsp
