#pragma once
// Zero-phase Butterworth band-pass for measured records.
//
// Why: a PZT record carries low-frequency drift and mains pick-up below the
// guided waves and digitiser noise above them; a band-pass around the waves
// raises the SNR the pickers see. It must not shift the onset in time, so the
// filter runs forward and backward (ObsPy's `zerophase=True`, MATLAB filtfilt).
//
// Contract: a 4th-order high-pass at lo_hz cascaded with a 4th-order low-pass
// at hi_hz, each two RBJ biquads with the Butterworth Q values (bilinear
// transform prewarped at the cut-off), applied forward then backward, so the
// magnitude response is |H|^2: 8th-order skirts, -6 dB at lo_hz and hi_hz,
// zero phase. The record is extended at both ends by odd reflection (about
// x_0 and x_{N-1}) over min(N - 1, 3 fs / lo_hz) samples to damp start-up
// transients. InputError unless 0 < lo_hz < hi_hz < fs / 2 and N >= 4.
// Being acausal, the filter spreads an onset by about one period of lo..hi
// in both directions: pick on raw data when sub-microsecond onsets matter.
#include <span>
#include <vector>

namespace hvi::dsp {

std::vector<double> bandpass_zero_phase(std::span<const double> x, double dt_s, double lo_hz,
                                        double hi_hz);

}  // namespace hvi::dsp
