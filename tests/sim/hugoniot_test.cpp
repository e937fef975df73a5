// Jump conditions against the reference numbers of DESIGN.md and against the
// conservation laws themselves.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/material.hpp"
#include "sim/hugoniot.hpp"

namespace {

using hvi::load_material;
using namespace hvi::sim;

TEST(Hugoniot, Al1100OnAl2024At4117MatchesDesignNumbers) {
  const auto a = load_material("al1100"), b = load_material("al2024");
  const auto j = planar_impact(a, b, 4117.0);
  EXPECT_NEAR(j.target.particle_velocity_m_s, 2037.0, 1.0);
  EXPECT_NEAR(j.target.shock_velocity_m_s, 8108.0, 2.0);
  EXPECT_NEAR(j.target.pressure_pa, 46.0e9, 0.05e9);
  EXPECT_NEAR(j.target.compression, 0.336, 0.001);
  // Both sides carry the same pressure; velocities add up to the impact speed.
  EXPECT_NEAR(j.projectile.pressure_pa / j.target.pressure_pa, 1.0, 1e-12);
  EXPECT_NEAR(j.target.particle_velocity_m_s + j.projectile.particle_velocity_m_s, 4117.0, 1e-9);
}

TEST(Hugoniot, SameMaterialSplitsVelocityInHalf) {
  const auto b = load_material("al2024");
  const auto j = planar_impact(b, b, 3000.0);
  EXPECT_NEAR(j.interface_velocity_m_s, 1500.0, 1e-9);
  EXPECT_NEAR(j.target.shock_velocity_m_s, 5382.0 + 1.338 * 1500.0, 1e-9);
}

TEST(Hugoniot, StateSatisfiesRankineHugoniotAndEq9Eq16) {
  const auto b = load_material("al2024");
  for (double up : {100.0, 1000.0, 2500.0, 5000.0}) {
    const auto s = shock_state(b, up);
    const double rho0 = b.density_kg_m3;
    // mass and momentum
    EXPECT_NEAR(rho0 * s.shock_velocity_m_s, s.density_kg_m3 * (s.shock_velocity_m_s - up),
                1e-9 * rho0 * s.shock_velocity_m_s);
    EXPECT_NEAR(s.pressure_pa, rho0 * s.shock_velocity_m_s * up, 1e-6);
    // energy: e_H = p/2 (1/rho0 - 1/rho)
    const double eh = 0.5 * s.pressure_pa * (1.0 / rho0 - 1.0 / s.density_kg_m3);
    EXPECT_NEAR(s.specific_energy_j_kg, eh, 1e-9 * eh);
    // Eq. 9 (p_H of mu) and Eq. 16 (Us of mu) describe the same curve.
    EXPECT_NEAR(hugoniot_pressure_pa(b, s.compression) / s.pressure_pa, 1.0, 1e-12);
    EXPECT_NEAR(shock_speed_from_compression(b, s.compression) / s.shock_velocity_m_s, 1.0, 1e-12);
  }
  // Weak shocks travel at the bulk speed.
  EXPECT_NEAR(shock_speed_from_compression(b, 0.0), b.bulk_sound_speed_m_s, 1e-9);
}

TEST(Hugoniot, InterfaceVelocityIsMonotoneAndBracketed) {
  const auto a = load_material("al1100"), b = load_material("al2024");
  double last = 0.0;
  for (double v = 500.0; v <= 20000.0; v += 500.0) {
    const auto j = planar_impact(a, b, v);
    EXPECT_GT(j.interface_velocity_m_s, last);
    EXPECT_LT(j.interface_velocity_m_s, v);
    EXPECT_NEAR(j.projectile.pressure_pa / j.target.pressure_pa, 1.0, 1e-10) << v;
    last = j.interface_velocity_m_s;
  }
  EXPECT_THROW(planar_impact(a, b, -1.0), hvi::InputError);
  EXPECT_THROW(planar_impact(a, b, std::nan("")), hvi::InputError);
}

TEST(Hugoniot, MaidenHoleForThePaperCase) {
  // 3 mm sphere, 2 mm plate, 4117 m/s: D = d (0.45 V (t/d)^(2/3) + 0.9) ~ 6.9 mm.
  EXPECT_NEAR(maiden_hole_diameter_m(0.003, 0.002, 4117.0), 6.94e-3, 0.02e-3);
}

}  // namespace
