#include "dsp/dispersion_request.hpp"

#include <cmath>

#include <fmt/core.h>

#include "core/error.hpp"
#include "core/material.hpp"

namespace hvi::dsp {

namespace {

std::string without_prefix(const std::string& what, const std::string& prefix) {
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

}  // namespace

PlateElastic checked_plate(const DispersionRequest& r, const DispersionOptionNames& n) {
  PlateElastic plate;
  plate.thickness_m = r.thickness_m;
  const bool speeds = r.cl_m_s || r.ct_m_s;
  if (r.material && speeds)
    throw InputError(n.material, fmt::format("give a material or {} and {}, not both", n.cl, n.ct));
  if (r.material) {
    const Material m = load_material(*r.material);
    plate.cl_m_s = m.longitudinal_speed_m_s();
    plate.ct_m_s = m.shear_speed_m_s();
  } else if (r.cl_m_s && r.ct_m_s) {
    plate.cl_m_s = *r.cl_m_s;
    plate.ct_m_s = *r.ct_m_s;
  } else if (r.cl_m_s) {
    throw InputError(n.ct, fmt::format("required with {} (shear speed in m/s)", n.cl));
  } else if (r.ct_m_s) {
    throw InputError(n.cl, fmt::format("required with {} (longitudinal speed in m/s)", n.ct));
  } else {
    throw InputError(n.material, fmt::format("required (or give both {} and {})", n.cl, n.ct));
  }
  // Name the offending option rather than the solver's parameter.
  const double d = r.thickness_m;
  if (!std::isfinite(d) || !(d > 0.0))
    throw InputError(n.thickness, fmt::format("must be positive (m), got {}", d));
  if (d > 0.1)
    throw InputError(n.thickness,
                     fmt::format("a thin plate is at most 0.1 m thick, got {} m (the value is in "
                                 "metres: 0.002 for 2 mm)",
                                 d));
  if (!std::isfinite(r.f_min_hz) || !(r.f_min_hz > 0.0))
    throw InputError(n.f_min, fmt::format("must be a positive frequency (Hz), got {}", r.f_min_hz));
  if (!std::isfinite(r.f_max_hz) || !(r.f_max_hz > r.f_min_hz))
    throw InputError(
        n.f_max, fmt::format("must exceed {} ({} Hz), got {}", n.f_min, r.f_min_hz, r.f_max_hz));
  if (r.points < 2 || r.points > 10'000'000)
    throw InputError(n.points, fmt::format("must be in [2, 1e7], got {}", r.points));
  if (!r.force && r.points > kMaxDispersionPoints)
    throw InputError(n.points, fmt::format("{} points would take minutes (about {:.0f} s); "
                                           "at most {} without {}",
                                           r.points, 1.9e-5 * static_cast<double>(r.points),
                                           kMaxDispersionPoints, n.force));
  if (!r.force && r.f_max_hz * d > kMaxFd_hz_m)
    throw InputError(n.f_max, fmt::format("f_max x thickness = {:.4g} MHz mm has hundreds of "
                                          "modes and would run for minutes; at most {:g} MHz mm "
                                          "without {}",
                                          r.f_max_hz * d * 1e-3, kMaxFd_hz_m * 1e-3, n.force));
  if (r.f_min_hz * d < kMinFd_hz_m)
    throw InputError(n.f_min, fmt::format("f_min x thickness = {:.3g} Hz mm; the roots are "
                                          "degenerate below {:g} Hz mm (raise {})",
                                          r.f_min_hz * d * 1e3, kMinFd_hz_m * 1e3, n.f_min));
  if (speeds) {
    const std::string both = n.cl + "/" + n.ct;
    if (!(plate.cl_m_s <= 1e5 && plate.ct_m_s <= 1e5))
      throw InputError(both, "bulk speeds of a solid are below 1e5 m/s (diamond: 18000)");
    if (!(plate.ct_m_s >= plate.cl_m_s / 100.0))
      throw InputError(
          n.ct, fmt::format("below {} / 100 (a Poisson ratio above 0.49995): no solid", n.cl));
    try {
      validate_plate(plate);
    } catch (const InputError& e) {
      throw InputError(both, without_prefix(e.what(), "plate: "));
    }
  }
  const double fd_over_ct = r.f_max_hz * d / plate.ct_m_s;
  if (!r.force && fd_over_ct > kMaxFdOverCt)
    throw InputError(speeds ? n.ct : n.material,
                     fmt::format("f_max x thickness / cT = {:.3g} shear half-wavelengths has "
                                 "hundreds of modes and would run for minutes; at most {:.3g} "
                                 "without {}",
                                 fd_over_ct, kMaxFdOverCt, n.force));
  return plate;
}

DispersionCurves dispersion_curves(const DispersionRequest& r, const DispersionOptionNames& n) {
  const PlateElastic plate = checked_plate(r, n);
  DispersionOptions options;
  options.f_min_hz = r.f_min_hz;
  options.f_max_hz = r.f_max_hz;
  options.n_freq = r.points;
  options.modes = r.modes;
  try {
    return rayleigh_lamb(plate, options);
  } catch (const InputError& e) {  // only the mode list is left unchecked here
    throw InputError(n.modes, without_prefix(e.what(), "dispersion options: "));
  }
}

}  // namespace hvi::dsp
