#pragma once
// First-arrival (S0 onset) pickers for guided-wave records.
//
// Why: location (paper, Eq. 19) needs the arrival time of the first S0 energy
// at each sensor, to a small fraction of a period, and must not be fed a time
// from a dead or noise-only channel. Four classic pickers are offered because
// they trade accuracy, robustness and cost differently (docs/pickers.md).
//
// Maths contract (x_k, k = 0..N-1, t_k = t0 + k dt)
//   Noise window [n_0, n_w) and search start n_p (samples before n_p hold noise only;
//   n_0 = 0 but for noise_span_s):
//   - noise_span_s = (a, b): n_0 = (a - t0)/dt, n_w = n_p = (b - t0)/dt;
//   - pre_trigger_s > 0: n_w = n_p = pre_trigger_s / dt (the user says so);
//   - else the record states its trigger (a Vallen record's Pretrigger, as
//     trigger_s): n_p = (trigger_s - t0) / dt - noise_guard_s / dt, n_w = n_p
//     (the guard keeps the onset that precedes the hardware trigger out);
//   - else the quiet leading stretch: blocks of b = max(16, m) samples, v_j the
//     variance of block j; the first j >= 4 with v_j > excursion_ratio x the
//     median of v_0..v_{j-1} is the first strong excursion, and
//     n_w = n_p = (j - 1) b. With none, the whole record is noise (n_w = N,
//     n_p = 0): the dead-channel test below decides.
//   A record shorter than 8 b, or whose window comes out shorter than 4
//   samples, uses the first 10 % (the rule before measured records came).
//   mu, sigma^2 = mean and variance over the noise window; y = x - mu, then the
//   optional zero-phase band-pass (band_hz, dsp/filter.hpp).
//   Noise floor sigma_e = max(sigma, noise_floor_fraction max|y|).
//   Short-time energy E_k = mean of y^2 over a centred window of m = sta_s/dt
//   samples, divided by sigma_e^2. Detection floor E_min: the chi-square
//   (m dof, Wilson-Hilferty) quantile that pure white noise exceeds with
//   probability false_alarm anywhere in the (N - n_p)/m windows after the
//   search start, inflated by 1 + 3 sqrt(2/n_w) for the error in sigma^2.
//   A channel is dead (no time, quality 0) when it is constant (max|y| <= 1e-9
//   max|x|), too short (n_w < 4 or N - n_p < 4), or max_{k >= n_p} E_k < E_min.
//   Onsets (all searched from k = n_p on):
//   - threshold-cfd (default): the first confirmed crossing of
//     hit_factor sigma_e (a hardware hit threshold, ~23 dB over the noise RMS)
//     lies in a lobe of y (the run of samples of one sign around it, at most
//     lta_s long); P = its peak |y|; the onset is the first time on the lobe's
//     rising edge where |y| reaches cfd_fraction P, linearly interpolated
//     (constant-fraction timing: independent of the channel's gain and of its
//     distance-dependent amplitude, and of the smooth numerical precursor an
//     explicit solver puts ahead of a noise-free front).
//   - threshold-aic: the same crossing c, refined by the AIC change point
//     (below) on the window [c - aic_window_s / 2, c + m).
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
//     aic, threshold-aic: q = q_snr (1 - exp(-D / 10)), D = the rise of AIC
//     h = max(2, m/4) samples either side of its minimum (the smaller side); a
//     difference of 10 in AIC is decisive evidence for the change point.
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
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace hvi::dsp {

enum class PickMethod { threshold_cfd, threshold_aic, threshold, sta_lta, aic, hinkley };

// "threshold-cfd", "threshold-aic", "threshold", "sta-lta" (or "sta_lta"), "aic",
// "hinkley" (underscores accepted for dashes); InputError otherwise.
PickMethod parse_pick_method(std::string_view name);
std::string to_string(PickMethod method);  // the names above, with dashes

struct PickOptions {
  PickMethod method = PickMethod::threshold_cfd;
  double pre_trigger_s = 0.0;   // 0: the record's stated trigger, else its quiet lead-in
  // Noise between these absolute times, search after them (a later mode whose
  // record holds the leakage of an earlier one); overrides pre_trigger_s.
  std::optional<std::pair<double, double>> noise_span_s;
  double noise_guard_s = 5e-6;  // left out of the noise before a stated trigger
  double excursion_ratio = 10.0;
  std::optional<std::pair<double, double>> band_hz;  // zero-phase band-pass (lo, hi)
  double hit_factor = 15.0;
  double cfd_fraction = 0.5;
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
  // The noise level is never taken below this fraction of the record's peak: simulated
  // records have no noise. 1e-5 (100 dB) is below what a 16-bit digitiser resolves, so
  // a measured record keeps its own noise (a Vallen AMSY-6 record reaches 80 dB). The
  // numerical precursor an explicit solver puts ahead of a front rises smoothly into it
  // and threshold-cfd times the lobe, not the precursor.
  double noise_floor_fraction = 1e-5;
};

struct Pick {
  std::optional<double> arrival_s;
  double quality = 0.0;
};

// InputError for dt <= 0, non-finite samples or options out of range.
// trigger_s: the record's hardware trigger when its file states one (Trace::trigger_s).
Pick pick_arrival(std::span<const double> x, double t0_s, double dt_s, const PickOptions& options,
                  std::optional<double> trigger_s = std::nullopt);

// One Arrival per first_arrival_channels(traces) channel, in that order.
std::vector<Arrival> pick_arrivals(const TraceSet& traces, const PickOptions& options);

struct ScreenedTrace {
  std::vector<double> samples;    // y = x - pre-trigger mean, zero after the packet
  std::optional<double> start_s;  // packet onset (nullopt: no packet found, samples = y)
  std::optional<double> end_s;    // last kept sample
};
// The screening step alone (for imaging with traces, paper section 4.2).
ScreenedTrace screen_first_arrival(std::span<const double> x, double t0_s, double dt_s,
                                   const PickOptions& options,
                                   std::optional<double> trigger_s = std::nullopt);

// The noise window the pickers use, for reports: [0, noise_end) samples, and
// where it came from ("span", "option", "trigger", "lead-in", "whole record", "10 %").
struct NoiseWindow {
  std::size_t noise_end = 0;    // n_w
  std::size_t search_from = 0;  // n_p
  std::string source;
};
NoiseWindow noise_window(std::span<const double> x, double t0_s, double dt_s,
                         const PickOptions& options, std::optional<double> trigger_s);

}  // namespace hvi::dsp
