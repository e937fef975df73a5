#pragma once
// Bloch analysis of the discretised plate: the FE grid's own dispersion curves,
// without a simulation.
//
// Why: the far field carries the Lamb waves the locator reads; how far the
// grid's S0/A0 speeds are off the continuum's (element size, layers,
// integration rule) is a property of the discretisation alone, and a 1-D
// eigenproblem per wavenumber answers it exactly.
//
// Contract: the straight-crested waves exp(i (k z - w t)) (plane strain in y,
// u_y = 0) of a plate of `layers` bricks hx = t / layers through the thickness
// and hz along z, with the solver's lumped mass and options.integration /
// options.hourglass_coefficient. Modes are sorted by omega; symmetric: u_z even
// and u_x odd about the mid-plane (S modes). Throws InputError unless
// layers >= 1, thickness > 0, hz > 0.
#include <vector>

#include "core/material.hpp"
#include "sim/fe/options.hpp"

namespace hvi::sim::fe {

struct BlochMode {
  double omega_rad_s = 0.0;
  bool symmetric = false;
};
std::vector<BlochMode> bloch_modes(const Material& material, double thickness_m, int layers,
                                   double hz, double k_rad_m, const Options& options = {});

}  // namespace hvi::sim::fe
