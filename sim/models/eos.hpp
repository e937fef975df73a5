#pragma once
// Equations of state: pressure p(rho, e) and the squared sound speed
//   c^2 = dp/drho|_e + (p / rho^2) dp/de|_rho,
// the isentropic derivative (what the CFL step and the artificial viscosity need).
// Pressure is positive in compression; e is specific internal energy (J/kg),
// zero in the reference state.
//
// MieGruneisen is the "shock EOS" of the paper (Eqs. 5-10): a linear Us-up
// Hugoniot, Us = c0 + s up, gives (Eq. 9)
//   p_H(rho) = rho0 c0^2 eta / (1 - s eta)^2,   eta = 1 - rho0/rho,
// and the Mie-Grueneisen form with Gamma rho = Gamma0 rho0 referenced to it,
//   p = p_H (1 - Gamma0 eta / 2) + Gamma0 rho0 e
//     = p_H (1 - Gamma mu / 2) + Gamma rho e   (Eq. 5, Gamma = Gamma0 rho0 / rho,
//                                                mu = rho/rho0 - 1).
// Heating adds pressure. On the Hugoniot, e = e_H = (p_H/2)(1/rho0 - 1/rho) and
// p = p_H exactly (the jump conditions, Eq. 6). Note that Gamma mu = Gamma0 eta:
// writing Gamma0 mu instead of Gamma mu in Eq. 5 breaks that identity.
// In tension (rho < rho0) the Hugoniot is not defined; the usual practice is
//   p = rho0 c0^2 mu + Gamma0 rho0 e.
// Near the singular compression s eta -> 1 (far beyond any state reached at
// 20 km/s) p_H is continued along its tangent at s eta = 0.9 so that a wild
// particle yields a large finite pressure, not an infinity.
#include <algorithm>

#include "core/material.hpp"

namespace hvi::sim::models {

struct EosResult {
  double p = 0.0;  // Pa
  // m^2/s^2. MieGruneisen floors it at 1e-2 c0^2: deep tension with a negative
  // energy can make dp/drho + p Gamma0 rho0 / rho^2 negative, and the state
  // must still set a finite time step and viscosity.
  double c2 = 0.0;
};

struct MieGruneisen {
  double rho0 = 0.0;
  double c0 = 0.0;
  double s = 0.0;
  double gamma0 = 0.0;
};

struct LinearEos {
  double rho0 = 0.0;
  double c0 = 0.0;  // bulk sound speed: K = rho0 c0^2
};

inline MieGruneisen mie_gruneisen(const Material& m) {
  return {m.density_kg_m3, m.bulk_sound_speed_m_s, m.hugoniot_slope, m.gruneisen};
}
inline LinearEos linear_eos(const Material& m) {
  return {m.density_kg_m3, m.bulk_sound_speed_m_s};
}

// p_H and dp_H/deta of Eq. 9 (eta = 1 - rho0/rho >= 0), tangent-continued past
// s eta = 0.9.
struct HugoniotPoint {
  double p = 0.0;
  double dp_deta = 0.0;
};
inline HugoniotPoint hugoniot(const MieGruneisen& m, double eta) {
  const double k = m.rho0 * m.c0 * m.c0;
  const double eta_max = m.s > 0.0 ? 0.9 / m.s : 1.0e300;
  const double ec = std::min(eta, eta_max);
  const double d = 1.0 - m.s * ec;
  const double p = k * ec / (d * d);
  const double dp = k * (1.0 + m.s * ec) / (d * d * d);
  if (eta <= eta_max) return {p, dp};
  return {p + dp * (eta - eta_max), dp};
}

// Eq. 9 as a function of density.
inline double hugoniot_pressure(const MieGruneisen& m, double rho) {
  return hugoniot(m, 1.0 - m.rho0 / rho).p;
}
// The energy jump of Eq. 6 from a state at rest with p0 = e0 = 0.
inline double hugoniot_energy(const MieGruneisen& m, double rho) {
  return 0.5 * hugoniot_pressure(m, rho) * (1.0 / m.rho0 - 1.0 / rho);
}

inline EosResult evaluate(const MieGruneisen& m, double rho, double e) {
  const double g0r0 = m.gamma0 * m.rho0;
  const double c02 = m.c0 * m.c0;
  EosResult r;
  double dp_drho = 0.0;
  if (rho >= m.rho0) {
    const double eta = 1.0 - m.rho0 / rho;
    const HugoniotPoint h = hugoniot(m, eta);
    const double f = 1.0 - 0.5 * m.gamma0 * eta;
    r.p = h.p * f + g0r0 * e;
    const double deta_drho = m.rho0 / (rho * rho);
    dp_drho = (h.dp_deta * f - 0.5 * m.gamma0 * h.p) * deta_drho;
  } else {
    r.p = m.rho0 * c02 * (rho / m.rho0 - 1.0) + g0r0 * e;
    dp_drho = c02;
  }
  r.c2 = std::max(dp_drho + r.p / (rho * rho) * g0r0, 1e-2 * c02);
  return r;
}

inline EosResult evaluate(const LinearEos& m, double rho, double /*e*/) {
  return {m.rho0 * m.c0 * m.c0 * (rho / m.rho0 - 1.0), m.c0 * m.c0};
}

}  // namespace hvi::sim::models
