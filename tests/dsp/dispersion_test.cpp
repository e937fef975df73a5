// Verification of the Rayleigh-Lamb solver against closed forms (plate speed,
// Kirchhoff flexural wave, Rayleigh speed, thickness resonances), against the
// classical tan(qh)/tan(ph) relation, and against finite differences of its own
// phase curves. Material: Al 2024 as in the paper, cL = 6531 m/s, cT = 3205 m/s,
// d = 2 mm.
#include "dsp/dispersion.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace hvi::dsp {
namespace {

constexpr double kPi = std::numbers::pi;
const PlateElastic kAl{6531.0, 3205.0, 0.002};

double omega(double f) {
  return 2.0 * kPi * f;
}

std::optional<LambRoot> find_root(const std::vector<LambRoot>& roots, const std::string& mode,
                                  bool forward = true) {
  for (const LambRoot& r : roots)
    if (r.mode == mode && (r.group_m_s > 0.0) == forward) return r;
  return std::nullopt;
}

int count_roots(const std::vector<LambRoot>& roots, const std::string& mode) {
  int n = 0;
  for (const LambRoot& r : roots) n += r.mode == mode;
  return n;
}

TEST(Dispersion, ClosedFormsForAl2024) {
  // Plate speed 2 cT sqrt(1 - cT^2/cL^2) = 5585.1 m/s (quoted as 5585 m/s).
  EXPECT_NEAR(plate_speed(6531.0, 3205.0), 5585.0, 0.5);
  // Rayleigh speed: the Viktorov approximation cR = cT (0.87 + 1.12 nu)/(1 + nu)
  // is good to ~0.5 %; and the cubic root must satisfy the Rayleigh equation.
  const double cr = rayleigh_speed(6531.0, 3205.0);
  const double r2 = std::pow(3205.0 / 6531.0, 2);
  const double nu = (1.0 - 2.0 * r2) / (2.0 * (1.0 - r2));
  EXPECT_NEAR(cr, 3205.0 * (0.87 + 1.12 * nu) / (1.0 + nu), 0.005 * cr);
  const double x = std::pow(cr / 3205.0, 2);
  EXPECT_NEAR(std::pow(2.0 - x, 2), 4.0 * std::sqrt(1.0 - x) * std::sqrt(1.0 - x * r2), 1e-12);
  // Cut-offs: A1 = cT/(2d); S1 = min(cT/d, cL/(2d)); S2 the other; A2 = 3cT/(2d).
  EXPECT_DOUBLE_EQ(cutoff_frequency_hz(kAl, "A1"), 3205.0 / 0.004);
  EXPECT_DOUBLE_EQ(cutoff_frequency_hz(kAl, "S1"), 3205.0 / 0.002);
  EXPECT_DOUBLE_EQ(cutoff_frequency_hz(kAl, "S2"), 6531.0 / 0.004);
  EXPECT_DOUBLE_EQ(cutoff_frequency_hz(kAl, "A2"), 3.0 * 3205.0 / 0.004);
  EXPECT_DOUBLE_EQ(cutoff_frequency_hz(kAl, "A3"), 6531.0 / 0.002);
  EXPECT_EQ(cutoff_frequency_hz(kAl, "S0"), 0.0);
  EXPECT_EQ(cutoff_frequency_hz(kAl, "A0"), 0.0);
}

TEST(Dispersion, S0TendsToPlateSpeedAtLowFrequency) {
  const DispersionCurves c = rayleigh_lamb(kAl);
  const double cpl = plate_speed(kAl.cl_m_s, kAl.ct_m_s);
  // At 1 kHz (k h = 1.1e-3) the first dispersive correction is
  // -nu^2 (k h)^2 / 6 ~ 2e-8 relative: demand 1e-6.
  const DispersionPoint& p = c.curve("S0").front();
  EXPECT_DOUBLE_EQ(p.f_hz, 1e3);
  EXPECT_NEAR(p.phase_m_s, cpl, 1e-6 * cpl);
  EXPECT_NEAR(p.group_m_s, cpl, 1e-6 * cpl);
}

TEST(Dispersion, A0TendsToFlexuralAsymptote) {
  // Kirchhoff is the leading term; the error is O((k d)^2), i.e. O(f): it must
  // fall below 0.1 % at 100 Hz and shrink tenfold per decade of frequency.
  DispersionOptions o;
  o.f_min_hz = 10.0;
  o.f_max_hz = 1e4;
  o.n_freq = 1000;  // 10, 20, ..., 10000 Hz
  o.modes = {"A0"};
  const DispersionCurves c = rayleigh_lamb(kAl, o);
  auto rel_err = [&](double f) {
    return std::abs(c.phase_velocity("A0", f) / flexural_phase_speed(kAl, f) - 1.0);
  };
  EXPECT_LT(rel_err(10.0), 1e-4);
  EXPECT_LT(rel_err(100.0), 1e-3);
  const double ratio = rel_err(1000.0) / rel_err(100.0);
  EXPECT_NEAR(ratio, 10.0, 0.5);
  // Flexural waves: cg = 2 cp at low frequency.
  const DispersionPoint& p = c.curve("A0").front();
  EXPECT_NEAR(p.group_m_s / p.phase_m_s, 2.0, 1e-3);
}

// k^2 is linear in f next to a cut-off: extrapolate it to zero from two roots
// just beside the cut-off and compare with the closed form.
double extrapolated_cutoff(const std::string& mode, double f_guess, double side, bool forward) {
  const double f1 = f_guess * (1.0 + side * 1e-6), f2 = f_guess * (1.0 + side * 2e-6);
  const std::optional<LambRoot> r1 = find_root(lamb_roots(kAl, f1), mode, forward);
  const std::optional<LambRoot> r2 = find_root(lamb_roots(kAl, f2), mode, forward);
  if (!r1 || !r2) return std::numeric_limits<double>::quiet_NaN();
  const double y1 = r1->k_rad_m * r1->k_rad_m, y2 = r2->k_rad_m * r2->k_rad_m;
  return f1 - y1 * (f2 - f1) / (y2 - y1);
}

TEST(Dispersion, CutoffsOfA1S1S2MatchThicknessResonances) {
  // A1 (thickness shear, cT/(2d)) and S2 (thickness stretch, cL/(2d)) start
  // forward; S1 (2 cT/(2d)) of this material is a backward wave whose k -> 0
  // from below its cut-off. S1 and S2 start only 2 % apart and bend k^2(f):
  // linear extrapolation over 1e-6 leaves ~1e-10, so demand 1e-9.
  const double a1 = cutoff_frequency_hz(kAl, "A1");
  const double s1 = cutoff_frequency_hz(kAl, "S1");
  const double s2 = cutoff_frequency_hz(kAl, "S2");
  EXPECT_NEAR(extrapolated_cutoff("A1", a1, +1.0, true), a1, 1e-9 * a1);
  EXPECT_NEAR(extrapolated_cutoff("S1", s1, -1.0, false), s1, 1e-9 * s1);
  EXPECT_NEAR(extrapolated_cutoff("S2", s2, +1.0, true), s2, 1e-9 * s2);
  // Below A1's cut-off there is no A1; just above it is there with cp >> cL.
  EXPECT_EQ(count_roots(lamb_roots(kAl, a1 * (1.0 - 1e-6)), "A1"), 0);
  const std::optional<LambRoot> r = find_root(lamb_roots(kAl, a1 * (1.0 + 1e-6)), "A1");
  ASSERT_TRUE(r.has_value());
  EXPECT_GT(r->phase_m_s, 100.0 * kAl.cl_m_s);
  // The reported curves agree: A1 and S2 start right at their cut-offs.
  const DispersionCurves c = rayleigh_lamb(kAl);
  EXPECT_DOUBLE_EQ(c.cutoff_hz("A1"), a1);
  EXPECT_DOUBLE_EQ(c.onset_hz("A1"), a1);
  EXPECT_GT(c.curve("A1").front().f_hz, a1);
  EXPECT_LT(c.curve("A1").front().f_hz, a1 + 4004.0);  // within one grid step
}

TEST(Dispersion, S1BackwardWaveReportsForwardBranchFromZgv) {
  // S1 of Al 2024 falls from its cut-off (1.6025 MHz) to a zero-group-velocity
  // minimum near f d = 2.94 MHz mm, as known for aluminium (ZGV resonance).
  const DispersionCurves c = rayleigh_lamb(kAl);
  const double zgv = c.onset_hz("S1");
  EXPECT_GT(zgv, 0.9 * c.cutoff_hz("S1"));
  EXPECT_LT(zgv, 0.95 * c.cutoff_hz("S1"));
  EXPECT_NEAR(zgv * kAl.thickness_m, 2.94e3, 0.03e3);
  // Two S1 roots just above the ZGV frequency, none just below.
  EXPECT_EQ(count_roots(lamb_roots(kAl, zgv * (1.0 + 1e-7)), "S1"), 2);
  EXPECT_EQ(count_roots(lamb_roots(kAl, zgv * (1.0 - 1e-7)), "S1"), 0);
  // Every reported S1 point is the forward branch (cg > 0, k above the ZGV k).
  for (const DispersionPoint& p : c.curve("S1")) EXPECT_GT(p.group_m_s, 0.0) << p.f_hz;
  // Group velocity vanishes at the onset: the interpolated value there is 0 and
  // grows continuously.
  EXPECT_EQ(c.group_velocity("S1", zgv), 0.0);
  EXPECT_TRUE(std::isnan(c.group_velocity("S1", zgv * (1.0 - 1e-9))));
  const std::optional<LambRoot> near = find_root(lamb_roots(kAl, zgv * (1.0 + 1e-6)), "S1");
  ASSERT_TRUE(near.has_value());
  EXPECT_LT(near->group_m_s, 50.0);
  EXPECT_NEAR(near->phase_m_s, c.phase_velocity("S1", zgv), 5e-3 * near->phase_m_s);
  // A band that starts between the ZGV and the cut-off finds the same onset.
  DispersionOptions o;
  o.f_min_hz = 1.5e6;
  o.f_max_hz = 1.7e6;
  o.n_freq = 11;
  o.modes = {"S1"};
  const DispersionCurves inner = rayleigh_lamb(kAl, o);
  EXPECT_NEAR(inner.onset_hz("S1"), zgv, 1e-10 * zgv);
  EXPECT_EQ(inner.curve("S1").size(), 11u);
  EXPECT_TRUE(std::isnan(inner.phase_velocity("S1", 1.49e6)));  // below the band
  // A grid too coarse to sample between the ZGV and the cut-off still finds it.
  o.f_min_hz = 1e3;
  o.f_max_hz = 2e6;
  o.n_freq = 4;  // 1 kHz, 667 kHz, 1.3337 MHz, 2 MHz: none inside (ZGV, cut-off)
  const DispersionCurves coarse = rayleigh_lamb(kAl, o);
  EXPECT_NEAR(coarse.onset_hz("S1"), zgv, 1e-10 * zgv);
}

TEST(Dispersion, ModesPresentExactlyWhereTheyPropagate) {
  const DispersionCurves c = rayleigh_lamb(kAl);
  const double step = (2e6 - 1e3) / 499.0;
  for (const std::string& m : c.modes()) {
    const double onset = c.onset_hz(m);
    // Number of grid frequencies in [onset, 2 MHz] (above 1 kHz).
    const double from = std::max(onset, 1e3);
    const auto expected = onset > 2e6
                              ? 0
                              : static_cast<std::size_t>(std::floor((2e6 - 1e3) / step + 1e-9) -
                                                         std::ceil((from - 1e3) / step - 1e-9) + 1);
    EXPECT_EQ(c.curve(m).size(), expected) << m;
  }
  EXPECT_TRUE(c.curve("A2").empty());  // A2 starts at 2.40 MHz
}

TEST(Dispersion, GroupVelocityMatchesFiniteDifferenceOfPhaseCurve) {
  // Central difference d(omega)/dk on a 500 Hz grid. Near an onset (A0 at f -> 0,
  // a cut-off, the ZGV) k ~ sqrt(f - f_on) and the difference has the truncation
  // error (df / (f - f_on))^2 / 8; allow twice that plus 2e-6 elsewhere.
  DispersionOptions o;
  o.n_freq = 3999;  // 1 kHz .. 2 MHz, df = 500 Hz
  const DispersionCurves c = rayleigh_lamb(kAl, o);
  int checked = 0;
  double worst = 0.0;
  for (const std::string& m : c.modes()) {
    const auto& pts = c.curve(m);
    for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
      const double x = 500.0 / (pts[i].f_hz - c.onset_hz(m));
      const double tol = 2e-6 + 0.25 * x * x;
      const double k0 = omega(pts[i - 1].f_hz) / pts[i - 1].phase_m_s;
      const double k2 = omega(pts[i + 1].f_hz) / pts[i + 1].phase_m_s;
      const double fd = (omega(pts[i + 1].f_hz) - omega(pts[i - 1].f_hz)) / (k2 - k0);
      const double err = std::abs(fd / pts[i].group_m_s - 1.0);
      worst = std::max(worst, err / tol);
      EXPECT_LT(err, tol) << m << " at " << pts[i].f_hz;
      ++checked;
    }
  }
  EXPECT_GT(checked, 12000);
  RecordProperty("worst_fd_err_over_tolerance", std::to_string(worst));
  std::printf("worst FD error / tolerance: %.3g\n", worst);
}

TEST(Dispersion, HighFrequencyLimitIsRayleighSpeed) {
  // f d = 40 MHz mm: S0 and A0 differ from cR by ~exp(-k d sqrt(1 - cR^2/cT^2))
  // ~ 1e-13; demand 1e-9. The other branches tend to cT from above. This also
  // exercises mode counting with ~25 branches per family.
  const auto roots = lamb_roots(kAl, 20e6);
  const double cr = rayleigh_speed(kAl.cl_m_s, kAl.ct_m_s);
  const std::optional<LambRoot> s0 = find_root(roots, "S0");
  const std::optional<LambRoot> a0 = find_root(roots, "A0");
  ASSERT_TRUE(s0.has_value());
  ASSERT_TRUE(a0.has_value());
  EXPECT_NEAR(s0->phase_m_s, cr, 1e-9 * cr);
  EXPECT_NEAR(a0->phase_m_s, cr, 1e-9 * cr);
  EXPECT_NEAR(s0->group_m_s, cr, 1e-8 * cr);
  EXPECT_NEAR(a0->group_m_s, cr, 1e-8 * cr);
  EXPECT_GT(s0->phase_m_s, a0->phase_m_s);  // S0 from above, A0 from below
  for (const LambRoot& r : roots)
    if (r.mode != "S0" && r.mode != "A0") {
      EXPECT_GT(r.phase_m_s, kAl.ct_m_s) << r.mode;
    }
  // At least one root per branch whose cut-off lies below 20 MHz (19 + 19).
  std::size_t branches = 0;
  for (const char* fam : {"S", "A"})
    for (int n = 0; cutoff_frequency_hz(kAl, fam + std::to_string(n)) < 20e6; ++n) {
      EXPECT_GE(count_roots(roots, fam + std::to_string(n)), 1) << fam << n;
      ++branches;
    }
  EXPECT_EQ(branches, 38u);
  EXPECT_GE(roots.size(), branches);
}

// Classical form, valid where p and q are both real (cp > cL):
// tan(qh)/q ... written without division: residual relative to term size.
double classical_residual(bool symmetric, double f, double cp) {
  const double w = omega(f), k = w / cp, h = 0.5 * kAl.thickness_m;
  const double p = std::sqrt(w * w / (kAl.cl_m_s * kAl.cl_m_s) - k * k);
  const double q = std::sqrt(w * w / (kAl.ct_m_s * kAl.ct_m_s) - k * k);
  const double b = (q * q - k * k) * (q * q - k * k);
  const double t1 =
      symmetric ? b * std::cos(p * h) * std::sin(q * h) : b * std::sin(p * h) * std::cos(q * h);
  const double t2 = symmetric ? 4.0 * k * k * p * q * std::sin(p * h) * std::cos(q * h)
                              : 4.0 * k * k * p * q * std::cos(p * h) * std::sin(q * h);
  return std::abs(t1 + t2) / (std::abs(t1) + std::abs(t2));
}

TEST(Dispersion, NoSpuriousRootsAndContinuousCurves) {
  DispersionOptions o;
  o.n_freq = 2000;
  const DispersionCurves c = rayleigh_lamb(kAl, o);
  const double dw = omega((2e6 - 1e3) / 1999.0);
  int classical = 0;
  bool crossed_cl = false, crossed_ct = false;
  for (const std::string& m : c.modes()) {
    const auto& pts = c.curve(m);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const DispersionPoint& p = pts[i];
      ASSERT_TRUE(std::isfinite(p.phase_m_s) && std::isfinite(p.group_m_s)) << m << p.f_hz;
      // A root of the real-valued relation to rounding (1e-9 of its terms).
      EXPECT_LT(rayleigh_lamb_residual(kAl, m, p.f_hz, p.phase_m_s), 1e-9) << m << " " << p.f_hz;
      // Where the textbook form is real it vanishes too (no root of ours is an
      // artefact of the rewriting).
      if (p.phase_m_s > 1.01 * kAl.cl_m_s) {
        EXPECT_LT(classical_residual(m[0] == 'S', p.f_hz, p.phase_m_s), 1e-8) << m << p.f_hz;
        ++classical;
      }
      EXPECT_GT(p.group_m_s, 0.0);
      EXPECT_LT(p.group_m_s, kAl.cl_m_s);  // no energy faster than the P wave
      if (i == 0) continue;
      // Continuity: on a forward branch k grows, and by the mean-value theorem
      // dk = dw / cg(somewhere between); allow 2 % for the curvature of cg.
      const DispersionPoint& q = pts[i - 1];
      crossed_cl |= (q.phase_m_s - kAl.cl_m_s) * (p.phase_m_s - kAl.cl_m_s) < 0.0;
      crossed_ct |= (q.phase_m_s - kAl.ct_m_s) * (p.phase_m_s - kAl.ct_m_s) < 0.0;
      const double dk = omega(p.f_hz) / p.phase_m_s - omega(q.f_hz) / q.phase_m_s;
      EXPECT_GT(dk, 0.0);
      if (q.f_hz < c.onset_hz(m) + 2e4) continue;  // cg ~ sqrt(f - onset) there
      const double lo = dw / std::max(p.group_m_s, q.group_m_s);
      const double hi = dw / std::min(p.group_m_s, q.group_m_s);
      EXPECT_GT(dk, 0.98 * lo) << m << " " << p.f_hz;
      EXPECT_LT(dk, 1.02 * hi) << m << " " << p.f_hz;
    }
  }
  EXPECT_GT(classical, 200);
  EXPECT_TRUE(crossed_cl);  // A1, S1 and S2 pass cp = cL, S0 passes cp = cT
  EXPECT_TRUE(crossed_ct);
}

TEST(Dispersion, StableAtFrequencyThicknessNearCutoffs) {
  // Approach A1's and S2's cut-offs from above by 1e-6 ... 1e-12 relative: the
  // root exists, is a root, and its k^2 shrinks in proportion (k^2 ~ f - fc;
  // the next term changes k^2/delta by ~50 delta for S2, so 1e-4 between decades).
  for (const std::string m : {"A1", "S2"}) {
    const double fc = cutoff_frequency_hz(kAl, m);
    double prev_ratio = 0.0;
    for (int e = 6; e <= 12; ++e) {
      const double delta = std::pow(10.0, -e);
      const std::optional<LambRoot> r = find_root(lamb_roots(kAl, fc * (1.0 + delta)), m);
      ASSERT_TRUE(r.has_value()) << m << " 1e-" << e;
      EXPECT_LT(rayleigh_lamb_residual(kAl, m, fc * (1.0 + delta), r->phase_m_s), 1e-9);
      const double ratio = r->k_rad_m * r->k_rad_m / delta;
      std::printf("%s 1e-%d k^2/delta %.9g\n", m.c_str(), e, ratio);
      if (e > 6) {
        EXPECT_NEAR(ratio, prev_ratio, 1e-4 * prev_ratio) << m << " 1e-" << e;
      }
      prev_ratio = ratio;
      EXPECT_GE(r->group_m_s, 0.0);
    }
  }
  // A grid that lands exactly on cut-offs (and starts at one) stays well defined.
  DispersionOptions o;
  o.f_min_hz = cutoff_frequency_hz(kAl, "A1");
  o.f_max_hz = 3.0 * o.f_min_hz;  // = A2's cut-off
  o.n_freq = 3;                   // f = A1, S1 (= 2 A1) and A2 cut-offs
  const DispersionCurves c = rayleigh_lamb(kAl, o);
  for (const DispersionPoint& p : c.points()) {
    EXPECT_TRUE(std::isfinite(p.phase_m_s)) << p.mode << " " << p.f_hz;
    EXPECT_TRUE(std::isfinite(p.group_m_s)) << p.mode << " " << p.f_hz;
  }
  EXPECT_EQ(c.curve("A1").size(), 2u);  // not at its own cut-off (k = 0)
}

TEST(Dispersion, InterpolationAgreesWithDirectRoots) {
  const DispersionCurves c = rayleigh_lamb(kAl);
  // Midway between samples (4 kHz apart) linear interpolation of slowness and
  // cg is good to 1e-3 away from onsets.
  for (double f : {101e3, 503e3, 1.201e6, 1.899e6}) {
    const auto roots = lamb_roots(kAl, f);
    for (const std::string m : {"S0", "A0", "A1"}) {
      if (f < c.onset_hz(m)) continue;
      const std::optional<LambRoot> r = find_root(roots, m);
      ASSERT_TRUE(r.has_value());
      EXPECT_NEAR(c.phase_velocity(m, f), r->phase_m_s, 1e-3 * r->phase_m_s) << m << f;
      EXPECT_NEAR(c.group_velocity(m, f), r->group_m_s, 1e-3 * r->group_m_s) << m << f;
    }
  }
  // Exactly on a sample the stored values come back.
  const DispersionPoint& p = c.curve("S0")[100];
  EXPECT_DOUBLE_EQ(c.group_velocity("S0", p.f_hz), p.group_m_s);
  EXPECT_NEAR(c.phase_velocity("S0", p.f_hz), p.phase_m_s, 1e-12 * p.phase_m_s);
  // Outside where a mode exists: NaN.
  EXPECT_TRUE(std::isnan(c.group_velocity("A1", 0.5 * c.cutoff_hz("A1"))));
  EXPECT_TRUE(std::isnan(c.phase_velocity("S0", 3e6)));
  EXPECT_TRUE(std::isnan(c.phase_velocity("S0", 500.0)));
  EXPECT_TRUE(std::isnan(c.group_velocity("A2", 1e6)));
  // Between a cut-off and the first sample: cp -> infinity, cg -> 0.
  EXPECT_EQ(c.group_velocity("A1", c.cutoff_hz("A1")), 0.0);
  EXPECT_TRUE(std::isinf(c.phase_velocity("A1", c.cutoff_hz("A1"))));
  EXPECT_THROW((void)c.curve("S7"), InputError);
}

TEST(Dispersion, CsvHasContractHeaderAndOneRowPerPoint) {
  DispersionOptions o;
  o.n_freq = 20;
  const DispersionCurves c = rayleigh_lamb(kAl, o);
  const std::string csv = c.to_csv();
  EXPECT_EQ(csv.rfind("f_hz,mode,phase_m_s,group_m_s\n", 0), 0u);
  std::size_t lines = 0;
  for (char ch : csv) lines += ch == '\n';
  EXPECT_EQ(lines, c.points().size() + 1);
  EXPECT_NE(csv.find("\n1000,S0,5585.08"), std::string::npos);
}

TEST(Dispersion, BadInputThrowsInputError) {
  EXPECT_THROW(rayleigh_lamb({6531.0, 3205.0, 0.0}), InputError);
  EXPECT_THROW(rayleigh_lamb({6531.0, 3205.0, -0.002}), InputError);
  EXPECT_THROW(rayleigh_lamb({6531.0, 3205.0, std::nan("")}), InputError);
  EXPECT_THROW(rayleigh_lamb({3205.0, 3205.0, 0.002}), InputError);  // ct >= cl
  EXPECT_THROW(rayleigh_lamb({3000.0, 3205.0, 0.002}), InputError);
  EXPECT_THROW(rayleigh_lamb({3600.0, 3205.0, 0.002}), InputError);  // nu < -1
  EXPECT_THROW(rayleigh_lamb({6531.0, 0.0, 0.002}), InputError);
  EXPECT_THROW(rayleigh_lamb({6531.0, -3205.0, 0.002}), InputError);
  EXPECT_THROW((void)cutoff_frequency_hz({6531.0, 3205.0, 0.0}, "A1"), InputError);
  auto bad = [](auto edit) {
    DispersionOptions o;
    edit(o);
    EXPECT_THROW(rayleigh_lamb(kAl, o), InputError);
  };
  bad([](DispersionOptions& o) { o.f_min_hz = 0.0; });
  bad([](DispersionOptions& o) { o.f_max_hz = 500.0; });
  bad([](DispersionOptions& o) { o.n_freq = 1; });
  bad([](DispersionOptions& o) { o.modes = {}; });
  bad([](DispersionOptions& o) { o.modes = {"S0", "S0"}; });
  bad([](DispersionOptions& o) { o.modes = {"B1"}; });
  bad([](DispersionOptions& o) { o.modes = {"S01"}; });
  bad([](DispersionOptions& o) { o.modes = {"S"}; });
  // Auxetic but admissible (nu = -0.5): accepted and solved.
  const double ct = 1000.0, cl = ct * std::sqrt(2.0 * 1.5 / 2.0);
  EXPECT_NO_THROW(
      rayleigh_lamb({cl, ct, 0.001}, DispersionOptions{1e3, 2e6, 50, {"S0", "A0", "S1"}}));
}

TEST(Dispersion, OtherPoissonRatiosCountModesConsistently) {
  // Poisson's ratio from -0.5 to 0.45 (cL/cT from 1.22 to 3.3): every grid
  // frequency solves (mode counting would throw otherwise), S0 starts at the
  // plate speed, and every point is a root.
  for (double nu : {-0.5, 0.0, 0.2, 1.0 / 3.0, 0.45}) {
    const double ct = 3000.0, cl = ct * std::sqrt(2.0 * (1.0 - nu) / (1.0 - 2.0 * nu));
    const PlateElastic plate{cl, ct, 0.003};
    DispersionOptions o{1e3, 3e6, 120, {"S0", "S1", "S2", "A0", "A1", "A2"}};
    const DispersionCurves c = rayleigh_lamb(plate, o);
    EXPECT_NEAR(c.curve("S0").front().phase_m_s, plate_speed(cl, ct), 1e-5 * cl) << nu;
    for (const DispersionPoint& p : c.points())
      EXPECT_LT(rayleigh_lamb_residual(plate, p.mode, p.f_hz, p.phase_m_s), 1e-9) << nu;
  }
}

}  // namespace
}  // namespace hvi::dsp
