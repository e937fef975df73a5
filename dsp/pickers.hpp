#pragma once
// First-arrival (S0 onset) pickers for guided-wave records.
//
// Why: location (paper, Eq. 19) needs the arrival time of the first S0 energy
// at each sensor, to a small fraction of a period, and must not be fed a time
// from a dead or noise-only channel. Four classic pickers are offered because
// they trade accuracy, robustness and cost differently (docs/pickers.md).
//
// Maths contract (x_k, k = 0..N-1, t_k = t0 + k dt)
//   Pre-trigger: the first n_p samples (pre_trigger_s / dt, or N/10 when 0) hold
//   noise only. mu, sigma^2 = their mean and mean square after removing mu;
//   y = x - mu. Noise floor sigma_e = max(sigma, 1e-6 max|y|).
//   Short-time energy E_k = mean of y^2 over a centred window of m = sta_s/dt
//   samples, divided by sigma_e^2. Detection floor E_min: the chi-square
//   (m dof, Wilson-Hilferty) quantile that pure white noise exceeds with
//   probability false_alarm anywhere in the (N - n_p)/m windows after the
//   pre-trigger, inflated by 1 + 3 sqrt(2/n_p) for the error in sigma^2.
//   A channel is dead (no time, quality 0) when it is constant (max|y| <= 1e-9
//   max|x|), too short (n_p < 4 or N - n_p < 4), or max_k E_k < E_min.
//   Onsets (all searched from k = n_p on):
//   - threshold: first |y_k| >= threshold_factor sigma_e, linearly interpolated.
//   - sta_lta: recursive STA/LTA (sta += (y^2 - sta)/n_sta, lta likewise,
//     both started at sigma^2); trigger at the first ratio >= trigger_ratio;
//     the onset is the last sample before the trigger (at most n_sta back) where
//     the ratio was <= 1, i.e. where the energy began to rise.
//   - aic (two-step): on the window [k0 - W/2, k0 + W/2), W = aic_window_s,
//     centred on the STA/LTA onset k0 (threshold onset if STA/LTA never triggers), Maeda's
//     AIC(j) = j ln var(w_0..w_{j-1}) + (L - j) ln var(w_j..w_{L-1});
//     onset = global minimum j*, reported at t_{j*} - dt/2 (the change lies
//     between samples j*-1 and j*).
//   - hinkley: on the same window, S_j = sum_{i<j} (w_i^2 - delta) with
//     delta = sigma_e sqrt(mean w^2) (the geometric mean of the noise and window
//     energies, so it is scale-free and lies between them); onset = argmin S_j,
//     reported at t_{j*} - dt/2.
//   Quality q in [0, 1]:
//     q_snr = clamp((10 log10 E_on - 10 log10 E_min) / 30 dB, 0, 1), where E_on
//     is max E_k over [onset, onset + 2m]: 0 at the noise
//     detection floor, 1 when the onset packet is 30 dB above it.
//     aic: q = q_snr (1 - exp(-D / 10)), D = the rise of AIC h = max(2, m/4)
//     samples either side of its minimum (the smaller side); a difference of 10
//     in AIC is decisive evidence for the change point.
//     others: q = q_snr.
//   A threshold or STA/LTA trigger whose next 2m samples do not rise above the
//   floor (q_snr = 0, a noise excursion) is skipped and the search continues.
//   A time is returned only when q > 0 and q >= min_quality; otherwise
//   {nullopt, 0}.
//   Screening (screen_s0): the first-arrival packet runs from the STA/LTA (or
//   threshold) onset to the first sample after its envelope peak (peak of the
//   moving RMS within screen_max_s) where the moving RMS falls below
//   max(screen_fraction * peak, 2 sigma_e), and at most screen_max_s; the
//   samples after it are set to zero (paper, section 4.2), then the method runs.
// Defaults suit HVI S0 (0.1-1 MHz) sampled at 1-10 MHz.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"

namespace hvi::dsp {

enum class PickMethod { threshold, sta_lta, aic, hinkley };

// "threshold", "sta-lta" (or "sta_lta"), "aic", "hinkley"; InputError otherwise.
PickMethod parse_pick_method(std::string_view name);
std::string to_string(PickMethod method);  // the names above ("sta-lta")

struct PickOptions {
  PickMethod method = PickMethod::aic;
  double pre_trigger_s = 0.0;  // 0: first 10% of the record
  double threshold_factor = 5.0;
  double sta_s = 2e-6;
  double lta_s = 20e-6;
  double trigger_ratio = 2.0;
  double aic_window_s = 10e-6;
  double false_alarm = 1e-3;  // per channel, for the dead-channel test
  bool screen_s0 = false;
  double screen_fraction = 0.1;
  double screen_max_s = 20e-6;
  double min_quality = 0.0;  // a time needs q > 0 (above the detection floor) and q >= this
  // The noise level is never taken below this fraction of the record's peak. Simulated
  // records have no noise but carry tiny numerical precursors (an explicit scheme moves
  // information one cell per step); 1e-3 (60 dB, more than a 12-bit digitiser resolves)
  // keeps those from triggering and is below the noise of any measured trace.
  double noise_floor_fraction = 1e-3;
};

struct Pick {
  std::optional<double> arrival_s;
  double quality = 0.0;
};

// InputError for dt <= 0, non-finite samples or options out of range.
Pick pick_arrival(std::span<const double> x, double t0_s, double dt_s, const PickOptions& options);

// One Arrival per first_arrival_channels(traces) channel, in that order.
std::vector<Arrival> pick_arrivals(const TraceSet& traces, const PickOptions& options);

struct ScreenedTrace {
  std::vector<double> samples;    // y = x - pre-trigger mean, zero after the packet
  std::optional<double> start_s;  // packet onset (nullopt: no packet found, samples = y)
  std::optional<double> end_s;    // last kept sample
};
// The screening step alone (for imaging with traces, paper section 4.2).
ScreenedTrace screen_first_arrival(std::span<const double> x, double t0_s, double dt_s,
                                   const PickOptions& options);

}  // namespace hvi::dsp
