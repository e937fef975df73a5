#pragma once
// A dispersion request as `hvi dispersion` and hvi.dispersion() take it (a
// material or both bulk speeds, the thickness, the band, the points, the modes),
// with its checks and work bounds. Why here: one rule for the command and the
// Python module, so a slip such as a thickness in millimetres is refused the
// same way by both (not minutes of root finding), and the bounds cannot drift.
// Each caller names its own options (DispersionOptionNames): the command says
// "--fmax: ...", the module "f_max_hz: ...".
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "dsp/dispersion.hpp"

namespace hvi::dsp {

// Work bounds (EPYC, one core): the default 500 points to f d = 4 MHz mm take
// 0.8 s, 500 points to 200 MHz mm 5.8 s, 1e5 points 1.9 s; beyond these a run
// goes on for minutes (root brackets grow with f d) unless forced.
inline constexpr double kMaxFd_hz_m = 1e5;  // 100 MHz mm
// The mode count grows with f d / cT: the bound above is 32 shear
// half-wavelengths across Al 2024 (cT 3100 m/s); a softer shear speed reaches
// it at a lower f d (cT = 10 m/s ran for ever).
inline constexpr double kMaxFdOverCt = kMaxFd_hz_m / 3100.0;
// Below 0.1 Hz mm the lowest roots are degenerate in double precision.
inline constexpr double kMinFd_hz_m = 1e-4;
inline constexpr std::size_t kMaxDispersionPoints = 200'000;

struct DispersionRequest {
  std::optional<std::string> material;   // data/materials/NAME.toml, or:
  std::optional<double> cl_m_s, ct_m_s;  // both bulk speeds
  double thickness_m = 0.0;
  double f_min_hz = DispersionOptions{}.f_min_hz;
  double f_max_hz = DispersionOptions{}.f_max_hz;
  std::size_t points = DispersionOptions{}.n_freq;
  std::vector<std::string> modes = DispersionOptions{}.modes;
  bool force = false;  // lift the work bounds
};

// What a caller calls each field in its messages; force is how to say "unless
// forced" ("--force", "force=True").
struct DispersionOptionNames {
  std::string material, cl, ct, thickness, f_min, f_max, points, modes, force;
};

// The plate of a checked request (the material's speeds or the given ones), or
// InputError naming the option, in the order the command has always checked.
PlateElastic checked_plate(const DispersionRequest& request, const DispersionOptionNames& names);

// rayleigh_lamb() of a checked request; an unknown mode is said as names.modes.
DispersionCurves dispersion_curves(const DispersionRequest& request,
                                   const DispersionOptionNames& names);

}  // namespace hvi::dsp
