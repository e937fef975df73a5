// Rayleigh-Lamb solver: see dispersion.hpp for the contract, docs/dispersion.md
// for the method and its accuracy/cost.
//
// Internally everything is dimensionless: lengths in units of the half
// thickness h, speeds in units of cT. Then xi = k h, Omega = w h / cT,
// u = xi^2, W = Omega^2, kappa^2 = (cL/cT)^2, P = W/kappa^2 - u, Q = W - u.
#include "dsp/dispersion.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <optional>
#include <type_traits>
#include <utility>

#include <fmt/core.h>

#include "core/error.hpp"

namespace hvi::dsp {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using cplx = std::complex<double>;

enum class Family { S, A };

struct ModeId {
  Family family = Family::S;
  int order = 0;
};

char family_letter(Family f) {
  return f == Family::S ? 'S' : 'A';
}

std::string mode_name(Family f, int order) {
  return fmt::format("{}{}", family_letter(f), order);
}

ModeId parse_mode(const std::string& name, const std::string& where) {
  constexpr int kMaxOrder = 50;
  if (name.size() < 2 || (name[0] != 'S' && name[0] != 'A'))
    throw InputError(where,
                     fmt::format("unknown mode '{}' (expected S<n> or A<n>, e.g. S0, A1)", name));
  int order = 0;
  for (std::size_t i = 1; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9' || (i == 1 && name[i] == '0' && name.size() > 2))
      throw InputError(where,
                       fmt::format("unknown mode '{}' (expected S<n> or A<n>, e.g. S0, A1)", name));
    order = order * 10 + (name[i] - '0');
    if (order > kMaxOrder)
      throw InputError(where,
                       fmt::format("mode '{}': order above {} is not supported", name, kMaxOrder));
  }
  return {name[0] == 'S' ? Family::S : Family::A, order};
}

double real_part(double x) {
  return x;
}
double real_part(const cplx& z) {
  return z.real();
}

// C(s) = cos(sqrt s), S(s) = sin(sqrt s)/sqrt s (h = 1), both entire in s. For
// s < 0 (cosh/sinh) both are multiplied by exp(-sqrt(-Re s)): a positive factor
// that keeps signs and roots and prevents overflow at large k h.
template <class T>
struct CosSinc {
  T c;
  T s;
};

template <class T>
CosSinc<T> cos_sinc(T s) {
  const double sr = real_part(s);
  if (std::abs(sr) < 1.0) {
    // Power series: C = sum (-s)^n/(2n)!, S = sum (-s)^n/(2n+1)!; 14 terms
    // leave an error below 1/29! for |s| < 1.
    const T m = -s;
    T tc = T(1.0), ts = T(1.0), c = T(1.0), sn = T(1.0);
    for (int n = 1; n <= 14; ++n) {
      const double a = 2.0 * n;
      tc *= m / ((a - 1.0) * a);
      ts *= m / (a * (a + 1.0));
      c += tc;
      sn += ts;
    }
    const double scale = sr < 0.0 ? std::exp(-std::sqrt(-sr)) : 1.0;
    return {c * scale, sn * scale};
  }
  if (sr > 0.0) {
    const T r = std::sqrt(s);
    return {std::cos(r), std::sin(r) / r};
  }
  if constexpr (std::is_same_v<T, double>) {
    const double r = std::sqrt(-s);
    const double e2 = std::exp(-2.0 * r);
    return {(1.0 + e2) * 0.5, (1.0 - e2) / (r * 2.0)};
  } else {
    const T r = std::sqrt(-s);
    const double g = std::sqrt(-sr);
    const T e1 = std::exp(r - g);
    const T e2 = std::exp(-r - g);
    return {(e1 + e2) * 0.5, (e1 - e2) / (r * 2.0)};
  }
}

// The two terms of the family's relation; D = t1 + t2.
template <class T>
std::pair<T, T> relation_terms(Family family, T u, T w, double kappa2) {
  const T p2 = w / kappa2 - u;
  const T q2 = w - u;
  const CosSinc<T> cp = cos_sinc(p2);
  const CosSinc<T> cq = cos_sinc(q2);
  const T b = q2 - u;
  if (family == Family::S) return {b * b * cp.c * cq.s, u * p2 * cp.s * cq.c * 4.0};
  return {b * b * cp.s * cq.c, u * q2 * cp.c * cq.s * 4.0};
}

template <class T>
T relation(Family family, T u, T w, double kappa2) {
  const auto [t1, t2] = relation_terms(family, u, w, kappa2);
  return t1 + t2;
}

// Brent's method on [a, b] with f(a) f(b) < 0; returns the root to ~ machine
// precision in u.
template <class F>
double brent_root(const F& f, double a, double b, double fa, double fb) {
  const double eps = std::numeric_limits<double>::epsilon();
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < 200; ++it) {
    if ((fb > 0) == (fc > 0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol = 2.0 * eps * std::abs(b) + 1e-300;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0.0) return b;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      double p, q, r;
      const double s = fb / fa;
      if (a == c) {
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {
        q = fa / fc;
        r = fb / fc;
        p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
        q = (q - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0)
        q = -q;
      else
        p = -p;
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    } else {
      d = m;
      e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : (m > 0 ? tol : -tol);
    fb = f(b);
  }
  return b;
}

// One root at fixed frequency, labelled by mode counting.
struct Root {
  double u = 0.0;   // xi^2
  double cg = 0.0;  // group velocity / cT
  int order = -1;   // branch
};

struct Plate {
  double h = 0.0;   // half thickness
  double ct = 0.0;  // shear speed
  double kappa2 = 0.0;
  double c_plate = 0.0;  // dimensionless plate speed
  double c_rayleigh = 0.0;

  double omega_of(double f_hz) const { return 2.0 * kPi * f_hz * h / ct; }
  double f_of(double omega) const { return omega * ct / (2.0 * kPi * h); }
};

// Dimensionless cut-offs of a family in increasing order, n = 1, 2, ...
double family_cutoff(Family family, int n, double kappa) {
  // Two interleaved series: shear m*pi (S) or (m+1/2)*pi (A), longitudinal
  // (m+1/2)*pi*kappa (S) or m*pi*kappa (A).
  int i = 0, j = 0;
  double value = 0.0;
  for (int count = 0; count < n; ++count) {
    const double shear = family == Family::S ? (i + 1) * kPi : (i + 0.5) * kPi;
    const double lon = family == Family::S ? (j + 0.5) * kPi * kappa : (j + 1) * kPi * kappa;
    if (shear <= lon) {
      value = shear;
      ++i;
    } else {
      value = lon;
      ++j;
    }
  }
  return value;
}

// Number of branches of a family propagating at Omega = number of cut-offs
// below Omega (S0/A0 count as the cut-off at 0).
int cutoffs_below(Family family, double omega, double kappa) {
  auto count = [](double x) {  // #{m >= 0 : m + offset < x}, x already divided
    return x <= 0.0 ? 0 : static_cast<int>(std::ceil(x));
  };
  int n = 1;
  if (family == Family::S) {
    n += std::max(0, count(omega / kPi) - 1);  // m pi, m >= 1
    n += count(omega / (kPi * kappa) - 0.5);   // (m + 1/2) pi kappa
  } else {
    n += count(omega / kPi - 0.5);                       // (m + 1/2) pi
    n += std::max(0, count(omega / (kPi * kappa)) - 1);  // m pi kappa, m >= 1
  }
  return n;
}

class Solver {
 public:
  explicit Solver(const PlateElastic& p) {
    plate_.h = 0.5 * p.thickness_m;
    plate_.ct = p.ct_m_s;
    kappa_ = p.cl_m_s / p.ct_m_s;
    plate_.kappa2 = kappa_ * kappa_;
    plate_.c_plate = plate_speed(p.cl_m_s, p.ct_m_s) / p.ct_m_s;
    plate_.c_rayleigh = rayleigh_speed(p.cl_m_s, p.ct_m_s) / p.ct_m_s;
  }

  const Plate& plate() const { return plate_; }
  double kappa() const { return kappa_; }

  // All real roots xi > 0 of one family at Omega, in decreasing xi, labelled.
  std::vector<Root> roots(Family family, double omega) const {
    const double w = omega * omega;
    // A0 is the slowest wave; its phase speed stays above half the smaller of
    // the Kirchhoff flexural speed and the Rayleigh speed, so xi_max bounds
    // every root. Mode counting catches the contrary and widens the range.
    const double c_kirchhoff = std::sqrt(omega * plate_.c_plate / std::sqrt(3.0));
    double xi_max = omega / (0.5 * std::min(c_kirchhoff, plate_.c_rayleigh));
    // Only S0 and A0 have cp < cT (xi > Omega), where D is smooth and has one
    // root per family; for cp > cT the grid resolves the oscillations of
    // cos/sin(p h), cos/sin(q h) in u = xi^2 (step in u below ~0.25).
    int n_fast = std::max(40, static_cast<int>(std::ceil(8.0 * omega * omega)));
    int n_slow = 60;
    const double tol_rel = 1e-9;
    const int lo = cutoffs_below(family, omega * (1.0 - tol_rel), kappa_);
    const int hi = cutoffs_below(family, omega * (1.0 + tol_rel), kappa_);
    std::string problem;
    for (int attempt = 0; attempt < 6; ++attempt) {
      std::vector<Root> found = scan(family, w, std::min(omega, xi_max), xi_max, n_fast, n_slow);
      problem = label(found, omega, lo, hi);
      if (problem.empty()) return found;
      xi_max *= 1.5;
      n_fast *= 3;
      n_slow *= 3;
    }
    throw NumericalError(fmt::format(
        "rayleigh_lamb: mode counting failed for the {} family at f = {:.9g} Hz ({})",
        family == Family::S ? "symmetric" : "antisymmetric", plate_.f_of(omega), problem));
  }

  double relation_value(Family family, double u, double w) const {
    return relation(family, u, w, plate_.kappa2);
  }

 private:
  // Walks the roots from large to small xi: a forward root (cg > 0) brings
  // branch N below Omega (N -> N+1), a backward one lifts branch N-1 above it.
  // Returns an empty string when the count ends at the number of cut-offs.
  static std::string label(std::vector<Root>& roots, double omega, int lo, int hi) {
    (void)omega;
    int n = 0;
    for (Root& r : roots) {
      if (!(r.cg != 0.0) || !std::isfinite(r.cg)) return "degenerate root";
      if (r.cg > 0.0) {
        r.order = n++;
      } else {
        if (n == 0) return "backward root above every branch";
        r.order = --n;
      }
    }
    if (n < lo || n > hi) return fmt::format("{} branches found, {} expected", n, lo);
    return {};
  }

  // Samples xi uniformly on [0, xi_mid] (n_fast steps) and [xi_mid, xi_max]
  // (n_slow steps), brackets sign changes and sharp minima of |D|, refines.
  std::vector<Root> scan(Family family, double w, double xi_mid, double xi_max, int n_fast,
                         int n_slow) const {
    const double kappa2 = plate_.kappa2;
    auto f = [&](double u) { return relation(family, u, w, kappa2); };
    const double d1 = xi_mid / n_fast;
    const double d2 = (xi_max - xi_mid) / n_slow;
    std::vector<double> us;
    us.reserve(static_cast<std::size_t>(n_fast + n_slow) + 2);
    // Sample 0 sits at u < 0 (D is even in xi and analytic in u), so a pair of
    // roots inside the first interval shows as a local minimum of |D| too.
    us.push_back(-d1 * d1);
    for (int i = 0; i <= n_fast; ++i) us.push_back((i * d1) * (i * d1));
    for (int i = 1; i <= n_slow; ++i) {
      const double xi = xi_mid + i * d2;
      us.push_back(xi * xi);
    }
    std::vector<double> ds(us.size());
    for (std::size_t i = 0; i < us.size(); ++i) ds[i] = f(us[i]);
    std::vector<std::pair<double, double>> brackets;
    auto positive = [](double v) { return v >= 0.0; };
    for (std::size_t i = 1; i + 1 < us.size(); ++i) {
      if (positive(ds[i]) != positive(ds[i + 1])) {
        brackets.emplace_back(us[i], us[i + 1]);
        continue;
      }
      // Near-double root (two roots closer than the grid, e.g. just above a ZGV
      // frequency): |D| has a sharp local minimum. Search it.
      const double a = std::abs(ds[i - 1]), b = std::abs(ds[i]), c = std::abs(ds[i + 1]);
      if (!(b <= a && b <= c) || positive(ds[i - 1]) != positive(ds[i])) continue;
      const double sgn = positive(ds[i]) ? 1.0 : -1.0;
      // Parabola through the three samples: skip broad extrema.
      const double x0 = us[i - 1], x1 = us[i], x2 = us[i + 1];
      const double d01 = (b - a) / (x1 - x0), d12 = (c - b) / (x2 - x1);
      const double curv = (d12 - d01) / (x2 - x0);
      if (curv > 0.0) {
        const double slope = d01 - curv * (x0 - x1);  // derivative at x1
        const double vmin = b - slope * slope / (4.0 * curv);
        if (vmin > 0.5 * b) continue;
      }
      const double left = std::max(0.0, x0);
      auto g = [&](double u) { return sgn * f(u); };
      if (auto split = golden_negative(g, left, x2)) {
        const double fl = f(left);
        if (positive(fl) != positive(f(*split))) brackets.emplace_back(left, *split);
        brackets.emplace_back(*split, x2);
        // The left bracket must not reuse [us[i], ...] found above; when left > x1
        // cannot happen since left <= x0 <= x1.
      }
    }
    std::vector<Root> roots;
    for (auto [a, b] : brackets) {
      const double fa = f(a), fb = f(b);
      if (positive(fa) == positive(fb)) continue;
      const double u = brent_root(f, a, b, fa, fb);
      if (!(u > 0.0)) continue;  // k = 0 exactly: frequency sits on a cut-off
      roots.push_back({u, group_velocity(family, u, w), -1});
    }
    std::sort(roots.begin(), roots.end(), [](const Root& x, const Root& y) { return x.u > y.u; });
    // Brackets from a near-double search can duplicate an ordinary bracket root.
    roots.erase(std::unique(roots.begin(), roots.end(),
                            [](const Root& x, const Root& y) {
                              return std::abs(x.u - y.u) <= 1e-13 * std::max(x.u, y.u);
                            }),
                roots.end());
    return roots;
  }

  // Golden-section search for a point where g < 0 in [a, b]; g > 0 at the ends.
  template <class G>
  static std::optional<double> golden_negative(const G& g, double a, double b) {
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - r * (b - a), x2 = a + r * (b - a);
    double g1 = g(x1), g2 = g(x2);
    for (int it = 0; it < 90; ++it) {
      if (g1 < 0.0) return x1;
      if (g2 < 0.0) return x2;
      if (g1 < g2) {
        b = x2;
        x2 = x1;
        g2 = g1;
        x1 = b - r * (b - a);
        g1 = g(x1);
      } else {
        a = x1;
        x1 = x2;
        g1 = g2;
        x2 = a + r * (b - a);
        g2 = g(x2);
      }
      if (b - a <= 1e-15 * std::max(std::abs(a), std::abs(b))) break;
    }
    return std::nullopt;
  }

  // cg/cT = dOmega/dxi = -(xi/Omega) D_u / D_W, with complex-step derivatives.
  double group_velocity(Family family, double u, double w) const {
    const double hu = 1e-20 * std::max(1.0, u);
    const double hw = 1e-20 * std::max(1.0, w);
    const double du = relation(family, cplx(u, hu), cplx(w, 0.0), plate_.kappa2).imag() / hu;
    const double dw = relation(family, cplx(u, 0.0), cplx(w, hw), plate_.kappa2).imag() / hw;
    return -std::sqrt(u / w) * du / dw;
  }

  Plate plate_;
  double kappa_ = 0.0;
};

const Root* forward_root(const std::vector<Root>& roots, int order) {
  for (const Root& r : roots)  // decreasing xi: the first of a branch is its forward root
    if (r.order == order) return &r;
  return nullptr;
}

DispersionPoint make_point(const Plate& p, double f_hz, const std::string& mode, double omega,
                           const Root& r) {
  return {f_hz, mode, p.ct * omega / std::sqrt(r.u), p.ct * r.cg};
}

// Lowest frequency at which branch `order` propagates, given that it does at
// f_hi (below its cut-off, so a ZGV lies below f_hi): bisection on presence.
std::pair<double, double> find_zgv(const Solver& solver, Family family, int order, double f_hi,
                                   double f_lo_hint) {
  const Plate& p = solver.plate();
  auto present = [&](double f) {
    return forward_root(solver.roots(family, p.omega_of(f)), order) != nullptr;
  };
  // lo: a frequency where the branch is absent (the previous grid frequency, or
  // found by stepping down; a branch n >= 1 is absent near f = 0).
  double lo = f_lo_hint;
  if (!(lo > 0.0 && lo < f_hi) || present(lo)) {
    double step = 1e-3 * f_hi;
    lo = f_hi;
    do {
      lo -= step;
      step *= 2.0;
      if (lo <= 1e-6 * f_hi) {
        lo = 1e-6 * f_hi;
        break;
      }
    } while (present(lo));
  }
  double hi = f_hi;
  for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (present(mid) ? hi : lo) = mid;
  }
  // Slowness at the ZGV point: midway between the merging forward/backward pair.
  const double omega = p.omega_of(hi);
  const auto roots = solver.roots(family, omega);
  double u_sum = 0.0;
  int n = 0;
  for (const Root& r : roots)
    if (r.order == order) {
      u_sum += std::sqrt(r.u);
      ++n;
    }
  const double xi = n > 0 ? u_sum / n : 0.0;
  return {hi, xi / (omega * p.ct)};
}

void check_options(const DispersionOptions& o) {
  const std::string where = "dispersion options";
  if (!std::isfinite(o.f_min_hz) || !(o.f_min_hz > 0.0))
    throw InputError(where, fmt::format("f_min must be a positive frequency, got {}", o.f_min_hz));
  if (!std::isfinite(o.f_max_hz) || !(o.f_max_hz > o.f_min_hz))
    throw InputError(where, fmt::format("f_max ({}) must be finite and above f_min ({})",
                                        o.f_max_hz, o.f_min_hz));
  if (o.n_freq < 2 || o.n_freq > 10'000'000)
    throw InputError(where, fmt::format("n_freq must be in [2, 1e7], got {}", o.n_freq));
  if (o.modes.empty()) throw InputError(where, "no modes requested");
  for (std::size_t i = 0; i < o.modes.size(); ++i) {
    parse_mode(o.modes[i], where);
    for (std::size_t j = 0; j < i; ++j)
      if (o.modes[j] == o.modes[i])
        throw InputError(where, fmt::format("mode '{}' requested twice", o.modes[i]));
  }
}

}  // namespace

void validate_plate(const PlateElastic& plate) {
  const std::string where = "plate";
  if (!std::isfinite(plate.thickness_m) || !(plate.thickness_m > 0.0))
    throw InputError(where, fmt::format("thickness must be positive, got {} m", plate.thickness_m));
  if (!std::isfinite(plate.ct_m_s) || !(plate.ct_m_s > 0.0))
    throw InputError(where, fmt::format("shear speed must be positive, got {} m/s", plate.ct_m_s));
  if (!std::isfinite(plate.cl_m_s) || !(plate.cl_m_s > plate.ct_m_s * std::sqrt(4.0 / 3.0)))
    throw InputError(where, fmt::format("longitudinal speed {} m/s must exceed sqrt(4/3) times the "
                                        "shear speed {} m/s (Poisson's ratio in (-1, 0.5))",
                                        plate.cl_m_s, plate.ct_m_s));
}

double plate_speed(double cl_m_s, double ct_m_s) {
  const double r = ct_m_s / cl_m_s;
  return 2.0 * ct_m_s * std::sqrt(1.0 - r * r);
}

double rayleigh_speed(double cl_m_s, double ct_m_s) {
  // x = (cR/cT)^2 is the only root in (0, 1) of
  // x^3 - 8 x^2 + (24 - 16/kappa^2) x - 16 (1 - 1/kappa^2) = 0; value -16(1-1/k^2) < 0
  // at 0 and 1 at 1.
  const double ik2 = (ct_m_s / cl_m_s) * (ct_m_s / cl_m_s);
  auto f = [&](double x) { return ((x - 8.0) * x + (24.0 - 16.0 * ik2)) * x - 16.0 * (1.0 - ik2); };
  const double x = brent_root(f, 0.0, 1.0, f(0.0), f(1.0));
  return ct_m_s * std::sqrt(x);
}

double flexural_phase_speed(const PlateElastic& plate, double f_hz) {
  const double w = 2.0 * kPi * f_hz;
  return std::sqrt(w * plate.thickness_m * plate_speed(plate.cl_m_s, plate.ct_m_s) /
                   std::sqrt(12.0));
}

double cutoff_frequency_hz(const PlateElastic& plate, const std::string& mode) {
  validate_plate(plate);
  const ModeId id = parse_mode(mode, "mode");
  if (id.order == 0) return 0.0;
  const double omega = family_cutoff(id.family, id.order, plate.cl_m_s / plate.ct_m_s);
  return omega * plate.ct_m_s / (kPi * plate.thickness_m);
}

double rayleigh_lamb_residual(const PlateElastic& plate, const std::string& mode, double f_hz,
                              double phase_m_s) {
  validate_plate(plate);
  const ModeId id = parse_mode(mode, "mode");
  const double h = 0.5 * plate.thickness_m;
  const double omega = 2.0 * kPi * f_hz * h / plate.ct_m_s;
  const double xi = omega * plate.ct_m_s / phase_m_s;
  const double kappa = plate.cl_m_s / plate.ct_m_s;
  const double u = xi * xi, w = omega * omega, k2 = kappa * kappa;
  const double d = relation(id.family, u, w, k2);
  // Scale of the terms that does not vanish where both terms do (for nu = 0 on
  // cp = cL both (q^2-k^2) and p^2 are zero).
  const CosSinc<double> cp = cos_sinc(w / k2 - u), cq = cos_sinc(w - u);
  const double den =
      (w + u) * (w + u) * (std::abs(cp.c) + std::abs(cp.s)) * (std::abs(cq.c) + std::abs(cq.s));
  return std::abs(d) / den;
}

std::vector<LambRoot> lamb_roots(const PlateElastic& plate, double f_hz) {
  validate_plate(plate);
  if (!std::isfinite(f_hz) || !(f_hz > 0.0))
    throw InputError("lamb_roots", fmt::format("frequency must be positive, got {} Hz", f_hz));
  const Solver solver(plate);
  const Plate& p = solver.plate();
  const double omega = p.omega_of(f_hz);
  std::vector<LambRoot> out;
  for (Family fam : {Family::S, Family::A})
    for (const Root& r : solver.roots(fam, omega))
      out.push_back({mode_name(fam, r.order), std::sqrt(r.u) / p.h, p.ct * omega / std::sqrt(r.u),
                     p.ct * r.cg});
  return out;
}

DispersionCurves rayleigh_lamb(const PlateElastic& plate, const DispersionOptions& options) {
  validate_plate(plate);
  check_options(options);
  const Solver solver(plate);
  const Plate& p = solver.plate();

  std::vector<ModeId> ids;
  int max_order[2] = {-1, -1};
  for (const std::string& m : options.modes) {
    ids.push_back(parse_mode(m, "dispersion options"));
    int& mo = max_order[ids.back().family == Family::S ? 0 : 1];
    mo = std::max(mo, ids.back().order);
  }
  std::vector<DispersionCurves::ModeCurve> curves(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    curves[i].name = options.modes[i];
    curves[i].cutoff_hz = cutoff_frequency_hz(plate, options.modes[i]);
    curves[i].onset_hz = curves[i].cutoff_hz;
    curves[i].points.reserve(options.n_freq);
  }

  const std::size_t n = options.n_freq;
  const double df = (options.f_max_hz - options.f_min_hz) / static_cast<double>(n - 1);
  std::vector<double> freqs(n);
  for (std::size_t i = 0; i < n; ++i)
    freqs[i] = i + 1 == n ? options.f_max_hz : options.f_min_hz + df * static_cast<double>(i);

  std::vector<std::size_t> first_index(ids.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const double omega = p.omega_of(freqs[i]);
    for (Family fam : {Family::S, Family::A}) {
      if (max_order[fam == Family::S ? 0 : 1] < 0) continue;
      const std::vector<Root> roots = solver.roots(fam, omega);
      for (std::size_t m = 0; m < ids.size(); ++m) {
        if (ids[m].family != fam) continue;
        if (const Root* r = forward_root(roots, ids[m].order)) {
          if (first_index[m] == n) first_index[m] = i;
          curves[m].points.push_back(make_point(p, freqs[i], curves[m].name, omega, *r));
        }
      }
    }
  }

  // Onsets: a branch that propagates below its cut-off is a backward wave whose
  // forward part starts at a ZGV point; find that frequency. Seen on the grid
  // below the cut-off, or (ZGV and cut-off within one grid step) just below it.
  for (std::size_t m = 0; m < ids.size(); ++m) {
    if (ids[m].order == 0) continue;
    const double fc = curves[m].cutoff_hz;
    double f_present = 0.0, lo_hint = 0.0;
    if (first_index[m] < n && freqs[first_index[m]] < fc * (1.0 - 1e-12)) {
      f_present = freqs[first_index[m]];
      lo_hint = first_index[m] > 0 ? freqs[first_index[m] - 1] : 0.0;
    } else if (fc > options.f_min_hz && fc <= options.f_max_hz) {
      const double f_below = fc * (1.0 - 1e-9);
      if (forward_root(solver.roots(ids[m].family, p.omega_of(f_below)), ids[m].order)) {
        f_present = f_below;
        const auto below = std::lower_bound(freqs.begin(), freqs.end(), f_below);
        lo_hint = below == freqs.begin() ? 0.0 : *(below - 1);
      }
    }
    if (f_present > 0.0) {
      const auto [f_zgv, slowness] =
          find_zgv(solver, ids[m].family, ids[m].order, f_present, lo_hint);
      curves[m].onset_hz = f_zgv;
      curves[m].onset_slowness_s_m = slowness;
    }
  }
  return DispersionCurves(plate, options.f_min_hz, std::move(curves));
}

// ---------------------------------------------------------------------------
// DispersionCurves

DispersionCurves::DispersionCurves(PlateElastic plate, double f_lo_hz,
                                   std::vector<ModeCurve> curves)
    : plate_(plate), f_lo_hz_(f_lo_hz), curves_(std::move(curves)) {}

std::vector<DispersionPoint> DispersionCurves::points() const {
  std::vector<DispersionPoint> out;
  for (const ModeCurve& c : curves_) out.insert(out.end(), c.points.begin(), c.points.end());
  return out;
}

const DispersionCurves::ModeCurve& DispersionCurves::find(const std::string& mode) const {
  for (const ModeCurve& c : curves_)
    if (c.name == mode) return c;
  throw InputError("mode", fmt::format("'{}' was not computed", mode));
}

const std::vector<DispersionPoint>& DispersionCurves::curve(const std::string& mode) const {
  return find(mode).points;
}

double DispersionCurves::cutoff_hz(const std::string& mode) const {
  return find(mode).cutoff_hz;
}
double DispersionCurves::onset_hz(const std::string& mode) const {
  return find(mode).onset_hz;
}

std::vector<std::string> DispersionCurves::modes() const {
  std::vector<std::string> out;
  for (const ModeCurve& c : curves_) out.push_back(c.name);
  return out;
}

namespace {

// Interpolation of (slowness k/w, cg) on a mode's samples. k(w) is a cubic
// Hermite with the exact slopes dk/dw = 1/cg (fourth order), or linear in k^2
// where that cubic would not be monotone (next to a cut-off, where k^2 is linear
// in w). cg^2 is linear in w: exact to leading order next to an onset, where
// cg ~ sqrt(w - w_on). From the onset (cg = 0) to the first sample, when the
// onset lies in the band, k - k_on and cg grow like sqrt(w - w_on).
std::pair<double, double> interpolate(const DispersionCurves::ModeCurve& c, double f,
                                      double f_lo_band) {
  const auto& pts = c.points;
  if (pts.empty() || !std::isfinite(f)) return {kNaN, kNaN};
  const double eps = 1e-12 * std::max(1.0, std::abs(pts.back().f_hz));
  if (f > pts.back().f_hz + eps) return {kNaN, kNaN};
  const double w = 2.0 * kPi * f;
  auto k_of = [](const DispersionPoint& q) { return 2.0 * kPi * q.f_hz / q.phase_m_s; };
  if (f < pts.front().f_hz) {
    const bool onset_inside = c.onset_hz >= f_lo_band && c.onset_hz > 0.0;
    if (!onset_inside || f < c.onset_hz) return {kNaN, kNaN};
    const DispersionPoint& b = pts.front();
    const double r = std::sqrt((f - c.onset_hz) / (b.f_hz - c.onset_hz));
    const double k_on = c.onset_slowness_s_m * 2.0 * kPi * c.onset_hz;
    const double k = k_on + r * (k_of(b) - k_on);
    return {k / w, r * b.group_m_s};
  }
  auto it = std::upper_bound(pts.begin(), pts.end(), f,
                             [](double x, const DispersionPoint& q) { return x < q.f_hz; });
  if (it == pts.end()) return {1.0 / pts.back().phase_m_s, pts.back().group_m_s};
  const DispersionPoint& b = *it;
  const DispersionPoint& a = *(it - 1);
  const double t = (f - a.f_hz) / (b.f_hz - a.f_hz);
  const double ka = k_of(a), kb = k_of(b);
  const double h = 2.0 * kPi * (b.f_hz - a.f_hz);
  const double dk = kb - ka;
  const double alpha = h / a.group_m_s / dk, beta = h / b.group_m_s / dk;
  double k;
  if (dk > 0.0 && alpha * alpha + beta * beta <= 9.0) {  // Fritsch-Carlson monotone
    const double t2 = t * t, t3 = t2 * t;
    k = (2 * t3 - 3 * t2 + 1) * ka + (t3 - 2 * t2 + t) * h / a.group_m_s + (-2 * t3 + 3 * t2) * kb +
        (t3 - t2) * h / b.group_m_s;
  } else {
    k = std::sqrt(ka * ka + t * (kb * kb - ka * ka));
  }
  const double g2 =
      a.group_m_s * a.group_m_s + t * (b.group_m_s * b.group_m_s - a.group_m_s * a.group_m_s);
  return {k / w, std::sqrt(std::max(0.0, g2))};
}

}  // namespace

double DispersionCurves::phase_velocity(const std::string& mode, double f_hz) const {
  const double s = interpolate(find(mode), f_hz, f_lo_hz_).first;
  if (std::isnan(s)) return kNaN;
  return s > 0.0 ? 1.0 / s : std::numeric_limits<double>::infinity();
}

double DispersionCurves::group_velocity(const std::string& mode, double f_hz) const {
  return interpolate(find(mode), f_hz, f_lo_hz_).second;
}

std::string DispersionCurves::to_csv() const {
  std::string out = "f_hz,mode,phase_m_s,group_m_s\n";
  for (const ModeCurve& c : curves_)
    for (const DispersionPoint& q : c.points)
      out += fmt::format("{:.10g},{},{:.10g},{:.10g}\n", q.f_hz, q.mode, q.phase_m_s, q.group_m_s);
  return out;
}

}  // namespace hvi::dsp
