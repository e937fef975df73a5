#include "dsp/morlet.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "dsp/fft_plan.hpp"
#include "dsp/fft_simd.hpp"

namespace hvi::dsp {

namespace {

constexpr const char* kWhere = "morlet";
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Beyond 38 standard deviations the Gaussian is below the smallest normal double.
constexpr double kFullSigmas = 38.0;

void validate(const MorletOptions& o) {
  if (!(o.f_min_hz > 0.0) || !std::isfinite(o.f_min_hz))
    throw InputError(kWhere, "f_min_hz must be positive and finite");
  if (!(o.f_max_hz >= o.f_min_hz) || !std::isfinite(o.f_max_hz))
    throw InputError(kWhere, "f_max_hz must be finite and >= f_min_hz");
  if (o.n_freq == 0) throw InputError(kWhere, "n_freq must be at least 1");
  if (!(o.omega0 >= 5.0) || !(o.omega0 <= 1000.0))
    throw InputError(
        kWhere,
        "omega0 must be in [5, 1000] (below 5 the Morlet wavelet needs its admissibility "
        "correction)");
  if (!(o.accuracy >= 1e-8 && o.accuracy <= 1e-2))
    throw InputError(kWhere, "accuracy must be in [1e-8, 1e-2]");
  if (o.threads < 0) throw InputError(kWhere, "threads must be >= 0");
}

struct Row {
  double mu = 0.0;                 // centre frequency in bins (f_c N dt)
  double sigma = 0.0;              // filter standard deviation in bins
  std::size_t k_lo = 0, k_hi = 0;  // band [k_lo, k_hi)
  std::size_t kc = 0;              // bin shifted to baseband index 0
  unsigned dexp = 0;               // decimation D = 2^dexp
  std::size_t m = 0;               // inverse FFT length N / D
};

struct Workspace {
  fft::ComplexBuffer zin;
  fft::ComplexBuffer zout;  // kLead leading and kTaps - kLead trailing circular copies
};

}  // namespace

std::vector<double> morlet_frequencies(const MorletOptions& o) {
  validate(o);
  std::vector<double> f(o.n_freq);
  if (o.n_freq == 1) {
    f[0] = o.f_min_hz;
    return f;
  }
  const double last = static_cast<double>(o.n_freq - 1);
  for (std::size_t i = 0; i < o.n_freq; ++i) {
    const double u = static_cast<double>(i) / last;
    f[i] = o.log_spacing ? o.f_min_hz * std::pow(o.f_max_hz / o.f_min_hz, u)
                         : o.f_min_hz + u * (o.f_max_hz - o.f_min_hz);
  }
  f.back() = o.f_max_hz;
  return f;
}

struct MorletTransform::Impl {
  std::size_t n = 0;
  double dt = 0.0;
  MorletOptions opt;
  std::vector<double> freqs;
  std::vector<std::size_t> coi_begin, coi_end;
  std::size_t nfft = 0;
  unsigned qmax = 0;
  std::vector<Row> rows;
  std::vector<fft::Plan> inverse;            // by dexp
  std::vector<std::vector<double>> weights;  // by dexp
  fft::RealBuffer fwd_in;
  fft::ComplexBuffer spec;
  fft::Plan forward;
  std::vector<Workspace> work;
  int threads = 1;

  void fill_band(const Row& row, fftw_complex* zin) const;
  void row(std::size_t i, Workspace& ws, double* out) const;
};

MorletTransform::MorletTransform(std::size_t n_samples, double dt_s, const MorletOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (n_samples == 0) throw InputError(kWhere, "no samples");
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw InputError(kWhere, "time step must be positive and finite");
  validate(options);
  const double nyquist = 0.5 / dt_s;
  if (options.f_max_hz > nyquist * (1.0 + 1e-12))
    throw InputError(kWhere, "f_max_hz (" + std::to_string(options.f_max_hz) +
                                 ") is above the Nyquist frequency (" + std::to_string(nyquist) +
                                 ")");
  // The magnitude map is n_samples x n_freq doubles: refuse what cannot be
  // held rather than fail half-way.
  constexpr double kMaxCells = 5e8;  // 4 GB
  if (static_cast<double>(n_samples) * static_cast<double>(options.n_freq) > kMaxCells)
    throw InputError(kWhere, "a scalogram of " + std::to_string(n_samples) + " samples x " +
                                 std::to_string(options.n_freq) +
                                 " frequencies exceeds 4 GB; reduce n_freq or decimate the trace");
  auto& d = *impl_;
  d.n = n_samples;
  d.dt = dt_s;
  d.opt = options;
  d.freqs = morlet_frequencies(options);
  const std::size_t nf = d.freqs.size();

  // Cone of influence: e-folding time sqrt(2) s of the wavelet power.
  d.coi_begin.resize(nf);
  d.coi_end.resize(nf);
  for (std::size_t i = 0; i < nf; ++i) {
    const double s = options.omega0 / (kTwoPi * d.freqs[i]);
    const double half = std::ceil(std::numbers::sqrt2 * s / dt_s - 1e-9);
    const std::size_t c =
        half >= static_cast<double>(n_samples) ? n_samples : static_cast<std::size_t>(half);
    d.coi_begin[i] = c;
    d.coi_end[i] = std::max(c, n_samples - c);
  }

  // Padding against circular wrap-around, then the FFT length.
  const double kappa = std::sqrt(2.0 * std::log(10.0 / options.accuracy));
  const double s_max = options.omega0 / (kTwoPi * d.freqs.front());
  // A reliable sample lies >= sqrt(2) s from both ends, so the wrapped-around
  // far end of the record is >= sqrt(2) s + P away from it: P = (kappa -
  // sqrt 2) s keeps the wrap below accuracy / 10 there. Rows with s > n /
  // (2 sqrt 2) have no reliable sample and do not set P.
  const double s_eff =
      std::min(s_max / dt_s, static_cast<double>(n_samples) / (2.0 * std::numbers::sqrt2));
  const double pad = std::ceil((kappa - std::numbers::sqrt2) * s_eff);
  const std::size_t need = n_samples + static_cast<std::size_t>(pad) + 4;
  // N is a multiple of 2^qmax on both paths, so that they compare like for like.
  d.qmax = 0;
  while (d.qmax < 12 && (need >> (d.qmax + 1)) >= 32) ++d.qmax;
  d.nfft = fft::good_size(need, std::size_t{1} << d.qmax);
  const std::size_t nfft = d.nfft;
  const std::size_t half_bins = nfft / 2;

  // Worst error of 6-point Lagrange interpolation for a tone on the flank of
  // the Gaussian band, relative to its amplitude: max_delta G(delta) nu^6
  // |prod(t - m)| / 6! at t = 1/2 = 0.0525 nu_sigma^6, nu_sigma = 2 pi sigma / M
  // (radians per decimated sample).
  const double nu_max = std::pow(options.accuracy / 0.0525, 1.0 / 6.0);
  d.rows.resize(nf);
  d.inverse.resize(d.qmax + 1);
  d.weights.resize(d.qmax + 1);
  const double bins_per_hz = static_cast<double>(nfft) * dt_s;
  for (std::size_t i = 0; i < nf; ++i) {
    Row& r = d.rows[i];
    r.mu = d.freqs[i] * bins_per_hz;
    r.sigma = r.mu / options.omega0;
    if (!options.band_limited) {
      r.k_lo = 1;
      r.k_hi =
          std::min(half_bins, static_cast<std::size_t>(std::floor(r.mu + kFullSigmas * r.sigma))) +
          1;
      r.kc = 0;
      r.dexp = 0;
      r.m = nfft;
      continue;
    }
    const double lo = std::ceil(r.mu - kappa * r.sigma);
    const double hi = std::floor(r.mu + kappa * r.sigma);
    r.k_lo = lo < 1.0 ? 1 : static_cast<std::size_t>(lo);
    r.k_hi = std::min(half_bins, static_cast<std::size_t>(std::max(hi, 1.0))) + 1;
    if (r.k_hi <= r.k_lo) r.k_hi = r.k_lo + 1;
    r.kc = (r.k_lo + r.k_hi - 1) / 2;
    const std::size_t reach = std::max(r.kc - r.k_lo, r.k_hi - 1 - r.kc);
    r.dexp = 0;
    for (unsigned q = d.qmax; q > 0; --q) {
      const std::size_t m = nfft >> q;
      const double nu = kTwoPi * r.sigma / static_cast<double>(m);
      if (m >= 16 && 2 * reach + 2 <= m && nu <= nu_max) {
        r.dexp = q;
        break;
      }
    }
    r.m = nfft >> r.dexp;
  }

  // Plans: one forward r2c, one inverse per decimation in use.
  const fft::Effort effort = options.measure_plans ? fft::Effort::measure : fft::Effort::estimate;
  d.fwd_in = fft::alloc_real(nfft);
  d.spec = fft::alloc_complex(half_bins + 1);
  d.forward = fft::plan_r2c(nfft, d.fwd_in.get(), d.spec.get(), effort);
  d.threads = options.threads == 0 ? omp_get_max_threads() : options.threads;
  d.threads = std::max(1, std::min(d.threads, static_cast<int>(nf)));
  d.work.resize(static_cast<std::size_t>(d.threads));
  for (auto& ws : d.work) {
    ws.zin = fft::alloc_complex(nfft);
    ws.zout = fft::alloc_complex(nfft + simd::kTaps);
  }
  for (const Row& r : d.rows) {
    if (d.inverse[r.dexp]) continue;
    d.inverse[r.dexp] = fft::plan_c2c_backward(r.m, d.work[0].zin.get(),
                                               d.work[0].zout.get() + simd::kLead, effort);
    if (r.dexp > 0) d.weights[r.dexp] = simd::lagrange_weights(std::size_t{1} << r.dexp);
  }
  for (auto& ws : d.work) std::fill(&ws.zin[0][0], &ws.zin[0][0] + 2 * nfft, 0.0);
}

MorletTransform::~MorletTransform() = default;
MorletTransform::MorletTransform(MorletTransform&&) noexcept = default;
MorletTransform& MorletTransform::operator=(MorletTransform&&) noexcept = default;

std::size_t MorletTransform::samples() const {
  return impl_->n;
}
std::size_t MorletTransform::fft_length() const {
  return impl_->nfft;
}
const std::vector<double>& MorletTransform::frequencies_hz() const {
  return impl_->freqs;
}
std::size_t MorletTransform::row_length(std::size_t i_f) const {
  return impl_->rows.at(i_f).m;
}
const MorletOptions& MorletTransform::options() const {
  return impl_->opt;
}

// zin[(k - kc) mod M] = X_k G_k / N over the band. zin is zero elsewhere:
// it is zeroed once at set-up and clear_band() restores the zeros after use.
void MorletTransform::Impl::fill_band(const Row& r, fftw_complex* zin) const {
  const std::size_t m = r.m;
  const double inv_n = 1.0 / static_cast<double>(nfft);
  const double a = 1.0 / (2.0 * r.sigma * r.sigma);
  std::size_t idx = r.k_lo >= r.kc ? (r.k_lo - r.kc) % m : (m - (r.kc - r.k_lo) % m) % m;
  // Gaussian by a two-term recurrence (g_{k+1} = g_k rho_k, rho_{k+1} = rho_k q),
  // restarted exactly every 128 bins; direct exp for narrow filters.
  const bool recur = r.sigma >= 8.0;
  double g = 0.0, rho = 0.0;
  const double q = std::exp(-2.0 * a);
  for (std::size_t k = r.k_lo; k < r.k_hi; ++k) {
    const double x = static_cast<double>(k) - r.mu;
    if (!recur || ((k - r.k_lo) & 127u) == 0) {
      g = 2.0 * inv_n * std::exp(-a * x * x);
      rho = std::exp(-a * (2.0 * x + 1.0));
    } else {
      g *= rho;
      rho *= q;
    }
    zin[idx][0] = spec[k][0] * g;
    zin[idx][1] = spec[k][1] * g;
    if (++idx == m) idx = 0;
  }
}

namespace {

void clear_band(const Row& r, fftw_complex* zin) {
  const std::size_t m = r.m;
  const std::size_t len = r.k_hi - r.k_lo;
  const std::size_t idx = r.k_lo >= r.kc ? (r.k_lo - r.kc) % m : (m - (r.kc - r.k_lo) % m) % m;
  const std::size_t first = std::min(len, m - idx);
  std::fill(&zin[idx][0], &zin[idx][0] + 2 * first, 0.0);
  std::fill(&zin[0][0], &zin[0][0] + 2 * (len - first), 0.0);
}

}  // namespace

void MorletTransform::Impl::row(std::size_t i, Workspace& ws, double* out) const {
  const Row& r = rows[i];
  fill_band(r, ws.zin.get());
  fftw_complex* z = ws.zout.get() + simd::kLead;
  // Out-of-place c2c plans preserve their input (FFTW's default).
  fftw_execute_dft(inverse[r.dexp].get(), ws.zin.get(), z);
  clear_band(r, ws.zin.get());
  if (r.dexp == 0) {
    simd::magnitude(&z[0][0], n, out);
    return;
  }
  const std::size_t m = r.m;
  // Circular neighbours for the interpolation stencil.
  for (std::size_t q = 1; q <= simd::kLead; ++q) {
    z[-static_cast<std::ptrdiff_t>(q)][0] = z[m - q][0];
    z[-static_cast<std::ptrdiff_t>(q)][1] = z[m - q][1];
  }
  for (std::size_t q = 0; q + simd::kLead < simd::kTaps; ++q) {
    z[m + q][0] = z[q][0];
    z[m + q][1] = z[q][1];
  }
  simd::interpolate_magnitude(&z[0][0], std::size_t{1} << r.dexp, weights[r.dexp].data(), n, out);
}

void MorletTransform::compute(std::span<const double> x, Scalogram& out, double t0_s) {
  auto& d = *impl_;
  if (x.size() != d.n)
    throw InputError(kWhere, "trace has " + std::to_string(x.size()) +
                                 " samples, transform expects " + std::to_string(d.n));
  for (std::size_t j = 0; j < x.size(); ++j)
    if (!std::isfinite(x[j]))
      throw InputError(kWhere, "sample " + std::to_string(j) + " is not finite (NaN or Inf)");
  std::copy(x.begin(), x.end(), d.fwd_in.get());
  std::fill(d.fwd_in.get() + d.n, d.fwd_in.get() + d.nfft, 0.0);
  fftw_execute(d.forward.get());

  const std::size_t nf = d.freqs.size();
  out.f_hz = d.freqs;
  out.t0_s = t0_s;
  out.dt_s = d.dt;
  out.n_time = d.n;
  out.coi_begin = d.coi_begin;
  out.coi_end = d.coi_end;
  if (out.magnitude.size() != nf * d.n) out.magnitude.resize(nf * d.n);
  double* mag = out.magnitude.data();
  const std::size_t n = d.n;
  if (d.threads == 1) {
    for (std::size_t i = 0; i < nf; ++i) d.row(i, d.work[0], mag + i * n);
  } else {
    // Highest frequencies (longest rows) first, then dynamic balancing.
    const long long nfl = static_cast<long long>(nf);
#pragma omp parallel for schedule(dynamic, 1) num_threads(d.threads)
    for (long long ii = nfl - 1; ii >= 0; --ii) {
      const auto i = static_cast<std::size_t>(ii);
      d.row(i, d.work[static_cast<std::size_t>(omp_get_thread_num())], mag + i * n);
    }
  }
}

Scalogram MorletTransform::compute(std::span<const double> x, double t0_s) {
  Scalogram s;
  compute(x, s, t0_s);
  return s;
}

Scalogram scalogram(std::span<const double> x, double dt_s, const MorletOptions& options) {
  return MorletTransform(x.size(), dt_s, options).compute(x);
}

}  // namespace hvi::dsp
