// The discretised FE plate against the Rayleigh-Lamb curves of dsp: group
// velocity of A0 (and S0) of the grid's own dispersion relation (Bloch analysis
// of 4 bricks through a 2 mm al2024 plate, the paper's 0.5 mm in-plane size) at
// two frequencies each, within 3 %.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/material.hpp"
#include "dsp/dispersion.hpp"
#include "sim/fe/solver.hpp"

namespace {

// Lowest mode of a family at wavenumber k.
double branch(const hvi::Material& m, double t, double hz, double k, bool symmetric) {
  for (const auto& md : hvi::sim::fe::bloch_modes(m, t, 4, hz, k))
    if (md.symmetric == symmetric && md.omega_rad_s > 0.0) return md.omega_rad_s;
  return NAN;
}

// Group velocity of the grid's branch at frequency f: solve w(k) = 2 pi f by
// bisection, then dw/dk by central differences.
double grid_group_velocity(const hvi::Material& m, double t, double hz, double f, bool symmetric) {
  const double w = 2.0 * std::numbers::pi * f;
  double lo = 1e-3, hi = std::numbers::pi / hz * 0.999;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (branch(m, t, hz, mid, symmetric) < w ? lo : hi) = mid;
  }
  const double k = 0.5 * (lo + hi), dk = 1e-4 * k;
  return (branch(m, t, hz, k + dk, symmetric) - branch(m, t, hz, k - dk, symmetric)) / (2.0 * dk);
}

TEST(FeLamb, GridGroupVelocitiesMatchRayleighLamb) {
  const auto m = hvi::load_material("al2024");
  const double t = 2e-3, hz = 0.5e-3;
  const hvi::dsp::PlateElastic plate{m.longitudinal_speed_m_s(), m.shear_speed_m_s(), t};
  hvi::dsp::DispersionOptions o;
  o.f_min_hz = 10e3;
  o.f_max_hz = 1e6;
  o.n_freq = 400;
  o.modes = {"S0", "A0"};
  const auto curves = hvi::dsp::rayleigh_lamb(plate, o);
  struct Case {
    const char* mode;
    double f;
  };
  for (const Case c : {Case{"A0", 50e3}, Case{"A0", 200e3}, Case{"S0", 100e3}, Case{"S0", 500e3}}) {
    const double fe = grid_group_velocity(m, t, hz, c.f, c.mode[0] == 'S');
    const double rl = curves.group_velocity(c.mode, c.f);
    std::printf("%s at %.0f kHz: grid cg %.1f m/s, Rayleigh-Lamb %.1f m/s (%+.2f %%)\n", c.mode,
                c.f / 1e3, fe, rl, 100.0 * (fe / rl - 1.0));
    EXPECT_NEAR(fe, rl, 0.03 * rl) << c.mode << " at " << c.f << " Hz";
  }
}

}  // namespace
