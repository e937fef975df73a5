#pragma once
// Transient records (one channel each, own start time) -> one TraceSet.
//
// Why: an AE system writes one record per channel and hit, each starting at
// its own trigger time minus its pre-trigger. Times are ticks of the system's
// time base (10 MHz for Vallen), so at 5 MHz two channels' samples sit half a
// sample apart. Everything downstream (mode split, spectra, pickers, convert)
// works on channels that share one time axis; putting the records on it here,
// once, by band-limited interpolation, keeps the picks sub-sample exact.
//
// Contract.
//   * All records share one sample interval dt (to 1e-6 relative); a record
//     with no samples, dt <= 0 or a non-finite sample is an InputError.
//   * Records with the same id are one channel in pieces (continuous mode):
//     in time order each must start within dt/4 of where the previous one
//     ended; a gap or an overlap is an InputError naming both records.
//   * The grid: t0 = the latest channel start, t_k = t0 + k dt, up to the
//     earliest channel end: the span every channel covers. Channels must
//     overlap, else InputError (select the records of one event).
//   * A channel offset by an integer number of samples is copied exactly;
//     one offset by a fraction f of dt is resampled with a 32-tap
//     Kaiser-windowed sinc (beta 8.6, unit DC gain; error below 1e-3 of the
//     amplitude up to 0.35 / dt in frequency), edge values held beyond the record.
//   * trigger_s of a channel is its first record's trigger (kept only if it
//     falls on the grid); channels are ordered by first appearance.
#include <optional>
#include <vector>

#include "core/types.hpp"

namespace hvi::dsp {

TraceSet assemble_records(const std::vector<Record>& records);

// x sampled at t0 + (k + f) dt from samples at t0 + k dt, f in [-1, 1]; the
// interpolation kernel of assemble_records.
std::vector<double> fractional_shift(const std::vector<double>& x, double f);

}  // namespace hvi::dsp
