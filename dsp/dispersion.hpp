#pragma once
// Rayleigh-Lamb dispersion of a free isotropic elastic plate.
//
// Why: an impact on a plate launches guided (Lamb) waves whose speeds depend on
// frequency. Reading arrival times, drawing group-velocity curves over a
// scalogram or choosing a location speed all need the phase and group velocity
// of the modes S0 S1 S2 A0 A1 A2 ... as functions of frequency.
//
// Maths contract. Plate of thickness d = 2h, bulk speeds cL > cT, wavenumber k,
// angular frequency w, p^2 = w^2/cL^2 - k^2, q^2 = w^2/cT^2 - k^2. With the entire
// functions C(s) = cos(sqrt(s) h) and S(s) = sin(sqrt(s) h)/sqrt(s) (cosh/sinh
// for s < 0, both real for every real s), the Rayleigh-Lamb relations are
//   symmetric:      (q^2-k^2)^2 C(p^2) S(q^2) + 4 k^2 p^2 S(p^2) C(q^2) = 0,
//   antisymmetric:  (q^2-k^2)^2 S(p^2) C(q^2) + 4 k^2 q^2 C(p^2) S(q^2) = 0,
// i.e. the classical tan(qh)/tan(ph) forms multiplied through so that they are
// real-analytic in (k^2, w^2) in every regime: no poles, and no spurious roots at
// the bulk speeds cp = cL (p = 0) or cp = cT (q = 0).
// Modes are named by order at fixed wavenumber: at each k the eigenfrequencies
// of one family are w_0(k) < w_1(k) < ... (same-family branches do not cross);
// mode S<n> / A<n> is branch n. Branch n >= 1 starts at k = 0 at the n-th
// non-zero thickness resonance of its family (cutoff_frequency_hz):
//   f = m cT / (2d) for odd m (A) or even m (S), f = m cL / (2d) for odd m (S)
//   or even m (A).
// Where a branch is a backward wave (w_n(k) falls from its cut-off to a
// zero-group-velocity minimum, e.g. S1 of aluminium just below 2 cT/(2d)), a
// frequency has two roots of that branch; this module reports the forward one
// (the larger k, group velocity >= 0) and the mode's onset_hz() is the ZGV
// frequency, which may lie below its cut-off.
// Phase velocity cp = w/k; group velocity cg = dw/dk by implicit
// differentiation of the relation (complex-step derivatives, exact to rounding).
// Every root is verified by mode counting: walking k from large to 0 at fixed w,
// the branch count must end at the number of cut-offs below w.
#include <cstddef>
#include <string>
#include <vector>

namespace hvi::dsp {

struct PlateElastic {
  double cl_m_s = 0.0;       // longitudinal (P) bulk speed
  double ct_m_s = 0.0;       // shear (S) bulk speed
  double thickness_m = 0.0;  // full thickness d
};

// Throws hvi::InputError unless speeds and thickness are finite and positive and
// cL > cT sqrt(4/3) (Poisson's ratio in (-1, 0.5)).
void validate_plate(const PlateElastic& plate);

struct DispersionOptions {
  double f_min_hz = 1e3;  // frequencies are linearly spaced from f_min to f_max
  double f_max_hz = 2e6;
  std::size_t n_freq = 500;
  std::vector<std::string> modes = {"S0", "S1", "S2", "A0", "A1", "A2"};
};

struct DispersionPoint {
  double f_hz = 0.0;
  std::string mode;
  double phase_m_s = 0.0;
  double group_m_s = 0.0;
};

// Result of rayleigh_lamb(): the sampled curves and interpolation on them.
class DispersionCurves {
 public:
  struct ModeCurve {
    std::string name;
    double cutoff_hz = 0.0;               // closed-form k = 0 resonance (0 for S0, A0)
    double onset_hz = 0.0;                // lowest propagating frequency (ZGV for a backward wave)
    double onset_slowness_s_m = 0.0;      // 1/cp at the onset (0 at a cut-off)
    std::vector<DispersionPoint> points;  // sorted by f
  };

  DispersionCurves() = default;
  // f_lo_hz: lowest frequency of the sampled band (an onset below it is not used
  // for interpolation).
  DispersionCurves(PlateElastic plate, double f_lo_hz, std::vector<ModeCurve> curves);

  // All points, mode by mode (in the order requested), each mode sorted by f.
  std::vector<DispersionPoint> points() const;
  // Points of one mode sorted by f (empty when it does not propagate in the band).
  // Unknown (not computed) mode: InputError.
  const std::vector<DispersionPoint>& curve(const std::string& mode) const;
  // Interpolation between samples (and from the onset to the first sample when
  // the onset lies inside the band): k(w) cubic Hermite with the exact slopes
  // 1/cg, cg^2 linear in f, square-root growth from an onset; see
  // docs/dispersion.md for the accuracy. NaN outside the sampled band or where
  // the mode does not propagate; cp = +inf exactly at a cut-off.
  double phase_velocity(const std::string& mode, double f_hz) const;
  double group_velocity(const std::string& mode, double f_hz) const;
  double cutoff_hz(const std::string& mode) const;
  double onset_hz(const std::string& mode) const;
  std::vector<std::string> modes() const;
  const PlateElastic& plate() const { return plate_; }
  // CSV with header f_hz,mode,phase_m_s,group_m_s (DESIGN.md), one row per point.
  std::string to_csv() const;

 private:
  const ModeCurve& find(const std::string& mode) const;
  PlateElastic plate_{};
  double f_lo_hz_ = 0.0;
  std::vector<ModeCurve> curves_;
};

// Phase and group velocity of the requested modes at n_freq linearly spaced
// frequencies. Bad plate or options (f_min <= 0, f_max <= f_min, n_freq < 2,
// unknown or repeated mode names) throw InputError; a mode-count failure that
// grid refinement cannot fix throws NumericalError naming the frequency.
DispersionCurves rayleigh_lamb(const PlateElastic& plate, const DispersionOptions& options = {});

// One real-wavenumber root of the Rayleigh-Lamb relation at a given frequency.
struct LambRoot {
  std::string mode;  // "S<n>" or "A<n>" (branch by mode counting)
  double k_rad_m = 0.0;
  double phase_m_s = 0.0;
  double group_m_s = 0.0;  // < 0 on a backward-wave branch
};
// Every propagating root (k > 0) of both families at f_hz, sorted by family then
// decreasing k; includes backward-wave roots that rayleigh_lamb() does not report.
std::vector<LambRoot> lamb_roots(const PlateElastic& plate, double f_hz);

// |D| / ((w^2/cT^2 + k^2)^2 h^4 (|C(p^2)|+|S(p^2)|/h)(|C(q^2)|+|S(q^2)|/h)) for
// the mode's family at (f_hz, phase_m_s): the relation relative to the size of
// its terms; ~1e-16 on a root, O(0.1..1) far from one. For tests and checks.
double rayleigh_lamb_residual(const PlateElastic& plate, const std::string& mode, double f_hz,
                              double phase_m_s);

// Closed forms.
// S0 at low frequency: sqrt(E / (rho (1 - nu^2))) = 2 cT sqrt(1 - cT^2/cL^2).
double plate_speed(double cl_m_s, double ct_m_s);
// Rayleigh surface-wave speed: the root in (0, cT) of the Rayleigh cubic; S0 and
// A0 tend to it at high frequency-thickness.
double rayleigh_speed(double cl_m_s, double ct_m_s);
// A0 at low frequency (Kirchhoff flexural wave): cp = sqrt(w) (D/(rho d))^(1/4)
// with D = E d^3 / (12 (1 - nu^2)), i.e. cp^2 = w d plate_speed / sqrt(12).
double flexural_phase_speed(const PlateElastic& plate, double f_hz);
// k = 0 thickness resonance where mode S<n>/A<n> starts (0 for S0 and A0).
double cutoff_frequency_hz(const PlateElastic& plate, const std::string& mode);

}  // namespace hvi::dsp
