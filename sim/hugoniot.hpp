#pragma once
// Rankine-Hugoniot jump conditions for materials with a linear Us-up Hugoniot
// (Us = c0 + s up, Table 1). They are the reference every shock-physics check
// is measured against: the flyer-plate test solves them for the plateau the SPH
// run must reproduce, and Eq. 16 turns a gauge's compression into a shock speed.
//
// Contract (per material, unshocked state rho0, p = 0, e = 0, at rest):
//   mass      rho0 Us = rho (Us - up)          -> mu = rho/rho0 - 1 = up / (Us - up)
//   momentum  p = rho0 Us up
//   energy    e_H = p/2 (1/rho0 - 1/rho) = up^2 / 2   (per unit mass)
// Planar impact of a projectile A at speed V on a target B at rest: the
// interface moves at u with p_B(u) = p_A(V - u) (impedance matching), solved
// exactly (a quadratic in u) to round-off.
#include "core/material.hpp"

namespace hvi::sim {

// The shocked state behind a steady shock in one material, in that material's
// rest frame before the shock.
struct ShockState {
  double particle_velocity_m_s = 0.0;  // up (jump in particle velocity)
  double shock_velocity_m_s = 0.0;     // Us
  double pressure_pa = 0.0;            // p_H
  double density_kg_m3 = 0.0;          // rho_H
  double compression = 0.0;            // mu = rho_H / rho0 - 1
  double specific_energy_j_kg = 0.0;   // e_H
};

// The two shocks of a planar impact. Velocities of the target are in the lab
// frame (target initially at rest); those of the projectile relative to the
// unshocked projectile (its shock runs back into it at Us - (V - up) in the lab).
struct PlanarImpact {
  double interface_velocity_m_s = 0.0;  // u, lab frame
  ShockState target;
  ShockState projectile;
};

// State behind a shock of particle-velocity jump up (>= 0) in material m.
ShockState shock_state(const Material& m, double particle_velocity_m_s);

// Hugoniot pressure as a function of compression mu (Eq. 9):
//   p_H = rho0 c0^2 mu (1 + mu) / (1 - (s - 1) mu)^2,   0 <= mu < 1/(s-1).
double hugoniot_pressure_pa(const Material& m, double compression);

// Shock speed from the compression behind it (Eq. 16): Us = c0 (1 + mu) / (1 - (s-1) mu).
double shock_speed_from_compression(const Material& m, double compression);

// Impedance matching of projectile on target at normal incidence, speed V > 0.
PlanarImpact planar_impact(const Material& projectile, const Material& target, double velocity_m_s);

// Maiden's empirical hole diameter for a sphere (diameter d) perforating a thin
// plate (thickness t) at speed V (km/s in the fit): D/d = 0.45 V (t/d)^(2/3) + 0.9.
// An order-of-magnitude reference (aluminium on aluminium, 2-7 km/s).
double maiden_hole_diameter_m(double sphere_diameter_m, double plate_thickness_m,
                              double velocity_m_s);

}  // namespace hvi::sim
