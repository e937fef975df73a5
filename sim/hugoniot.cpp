#include "sim/hugoniot.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace hvi::sim {

ShockState shock_state(const Material& m, double up) {
  if (!(up >= 0.0) || !std::isfinite(up))
    throw InputError("shock_state",
                     "particle velocity must be finite and >= 0, got " + std::to_string(up));
  ShockState s;
  s.particle_velocity_m_s = up;
  s.shock_velocity_m_s = m.bulk_sound_speed_m_s + m.hugoniot_slope * up;
  s.pressure_pa = m.density_kg_m3 * s.shock_velocity_m_s * up;
  s.compression = up / (s.shock_velocity_m_s - up);
  s.density_kg_m3 = m.density_kg_m3 * (1.0 + s.compression);
  s.specific_energy_j_kg = 0.5 * up * up;
  return s;
}

double hugoniot_pressure_pa(const Material& m, double mu) {
  const double d = 1.0 - (m.hugoniot_slope - 1.0) * mu;
  if (mu < 0.0 || d <= 0.0)
    throw InputError("hugoniot_pressure_pa",
                     "compression outside [0, 1/(s-1)) for material " + m.name);
  const double c0 = m.bulk_sound_speed_m_s;
  return m.density_kg_m3 * c0 * c0 * mu * (1.0 + mu) / (d * d);
}

double shock_speed_from_compression(const Material& m, double mu) {
  const double d = 1.0 - (m.hugoniot_slope - 1.0) * mu;
  if (mu < 0.0 || d <= 0.0)
    throw InputError("shock_speed_from_compression",
                     "compression outside [0, 1/(s-1)) for material " + m.name);
  return m.bulk_sound_speed_m_s * (1.0 + mu) / d;
}

PlanarImpact planar_impact(const Material& a, const Material& b, double v) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw InputError("planar_impact", "impact speed must be finite and > 0");
  // p_B(u) = rho_B (c_B + s_B u) u  =  p_A(w) = rho_A (c_A + s_A w) w,  w = V - u.
  const double qa = b.density_kg_m3 * b.hugoniot_slope,
               la = b.density_kg_m3 * b.bulk_sound_speed_m_s;
  const double qb = a.density_kg_m3 * a.hugoniot_slope,
               lb = a.density_kg_m3 * a.bulk_sound_speed_m_s;
  // (qa - qb) u^2 + (la + 2 qb V + lb) u - (qb V^2 + lb V) = 0
  const double A = qa - qb, B = la + 2.0 * qb * v + lb, C = -(qb * v * v + lb * v);
  double u;
  if (std::abs(A) < 1e-12 * std::abs(B) / v) {
    u = -C / B;
  } else {
    // Root in (0, V); the numerically stable form avoids cancellation.
    const double disc = std::sqrt(B * B - 4.0 * A * C);
    u = (2.0 * -C) / (B + disc);
  }
  // One Newton step polishes to round-off.
  const auto f = [&](double x) {
    const double w = v - x;
    return (la + qa * x) * x - (lb + qb * w) * w;
  };
  const double df = la + 2.0 * qa * u + lb + 2.0 * qb * (v - u);
  u -= f(u) / df;
  PlanarImpact out;
  out.interface_velocity_m_s = u;
  out.target = shock_state(b, u);
  out.projectile = shock_state(a, v - u);
  return out;
}

double maiden_hole_diameter_m(double d, double t, double v) {
  if (!(d > 0.0) || !(t > 0.0) || !(v > 0.0))
    throw InputError("maiden_hole_diameter_m", "diameter, thickness and speed must be > 0");
  return d * (0.45 * (v / 1000.0) * std::pow(t / d, 2.0 / 3.0) + 0.9);
}

}  // namespace hvi::sim
