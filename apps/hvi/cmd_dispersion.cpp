// hvi dispersion: Rayleigh-Lamb phase and group velocity curves of a plate,
// written as CSV f_hz,mode,phase_m_s,group_m_s (DESIGN.md).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "apps/hvi/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/material.hpp"
#include "dsp/dispersion.hpp"

namespace hvi::app {

namespace {

struct DispersionArgs {
  std::string material;
  double thickness_m = 0.0;
  double f_min_hz = 1e3;
  double f_max_hz = 2e6;
  std::size_t points = 500;
  double cl_m_s = std::nan("");
  double ct_m_s = std::nan("");
  std::vector<std::string> modes = {"S0", "S1", "S2", "A0", "A1", "A2"};
  std::string out;
  bool force = false;
};

// Work bounds (EPYC, one core): the default 500 points to f d = 4 MHz mm take
// 0.8 s, 500 points to 200 MHz mm 5.8 s, 1e5 points 1.9 s; beyond these a run
// goes on for minutes (root brackets grow with f d) unless --force says so.
constexpr double kMaxFd_hz_m = 1e5;  // 100 MHz mm
// The mode count grows with f d / cT: the bound above is 32 shear
// half-wavelengths across Al 2024 (cT 3100 m/s); a softer shear speed reaches
// it at a lower f d (cT = 10 m/s ran for ever).
constexpr double kMaxFdOverCt = kMaxFd_hz_m / 3100.0;
// Below 0.1 Hz mm the lowest roots are degenerate in double precision.
constexpr double kMinFd_hz_m = 1e-4;
constexpr std::size_t kMaxPoints = 200'000;

}  // namespace

Runner add_dispersion(CLI::App& app) {
  auto args = std::make_shared<DispersionArgs>();
  CLI::App* cmd = app.add_subcommand(
      "dispersion",
      "Rayleigh-Lamb dispersion curves (phase and group velocity) of an isotropic plate");
  CLI::Option* material =
      cmd->add_option("--material", args->material, "material name (data/materials/NAME.toml)");
  cmd->add_option("--thickness", args->thickness_m, "plate thickness in m, e.g. 0.002")->required();
  cmd->add_option("--fmin", args->f_min_hz, "lowest frequency in Hz")->capture_default_str();
  cmd->add_option("--fmax", args->f_max_hz, "highest frequency in Hz")->capture_default_str();
  cmd->add_option("--points", args->points, "number of linearly spaced frequencies")
      ->capture_default_str();
  CLI::Option* cl = cmd->add_option("--cl", args->cl_m_s, "longitudinal speed in m/s (with --ct)");
  CLI::Option* ct = cmd->add_option("--ct", args->ct_m_s, "shear speed in m/s (with --cl)");
  cmd->add_option("--modes", args->modes, "modes to compute, e.g. S0,A0,A1")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output CSV (f_hz,mode,phase_m_s,group_m_s)")->required();
  cmd->add_flag("--force", args->force,
                "allow more than 200000 points or f_max x thickness above 100 MHz mm");
  cl->excludes(material);
  ct->excludes(material);

  return [args, material, cl, ct] {
    dsp::PlateElastic plate;
    plate.thickness_m = args->thickness_m;
    if (material->count() > 0) {
      const Material m = load_material(args->material);
      plate.cl_m_s = m.longitudinal_speed_m_s();
      plate.ct_m_s = m.shear_speed_m_s();
    } else if (cl->count() > 0 && ct->count() > 0) {
      plate.cl_m_s = args->cl_m_s;
      plate.ct_m_s = args->ct_m_s;
    } else if (cl->count() > 0) {
      throw InputError("--ct", "required with --cl (shear speed in m/s)");
    } else if (ct->count() > 0) {
      throw InputError("--cl", "required with --ct (longitudinal speed in m/s)");
    } else {
      throw InputError("--material", "required (or give both --cl and --ct)");
    }
    // Name the offending option rather than the solver's parameter.
    if (!std::isfinite(plate.thickness_m) || !(plate.thickness_m > 0.0))
      throw InputError("--thickness",
                       fmt::format("must be positive (m), got {}", plate.thickness_m));
    if (plate.thickness_m > 0.1)
      throw InputError("--thickness",
                       fmt::format("a thin plate is at most 0.1 m thick, got {} m (the value is in "
                                   "metres: 0.002 for 2 mm)",
                                   plate.thickness_m));
    if (!std::isfinite(args->f_min_hz) || !(args->f_min_hz > 0.0))
      throw InputError("--fmin",
                       fmt::format("must be a positive frequency (Hz), got {}", args->f_min_hz));
    if (!std::isfinite(args->f_max_hz) || !(args->f_max_hz > args->f_min_hz))
      throw InputError("--fmax", fmt::format("must exceed --fmin ({} Hz), got {}", args->f_min_hz,
                                             args->f_max_hz));
    if (args->points < 2 || args->points > 10'000'000)
      throw InputError("--points", fmt::format("must be in [2, 1e7], got {}", args->points));
    if (!args->force && args->points > kMaxPoints)
      throw InputError(
          "--points",
          fmt::format("{} points would take minutes (about {:.0f} s); "
                      "at most {} without --force",
                      args->points, 1.9e-5 * static_cast<double>(args->points), kMaxPoints));
    if (!args->force && args->f_max_hz * plate.thickness_m > kMaxFd_hz_m)
      throw InputError("--fmax",
                       fmt::format("f_max x thickness = {:.4g} MHz mm has hundreds of "
                                   "modes and would run for minutes; at most {:g} MHz mm "
                                   "without --force",
                                   args->f_max_hz * plate.thickness_m * 1e-3, kMaxFd_hz_m * 1e-3));
    if (args->f_min_hz * plate.thickness_m < kMinFd_hz_m)
      throw InputError("--fmin",
                       fmt::format("f_min x thickness = {:.3g} Hz mm; the roots are "
                                   "degenerate below {:g} Hz mm (raise --fmin)",
                                   args->f_min_hz * plate.thickness_m * 1e3, kMinFd_hz_m * 1e3));
    if (cl->count() > 0 && !(args->cl_m_s <= 1e5 && args->ct_m_s <= 1e5))
      throw InputError("--cl/--ct", "bulk speeds of a solid are below 1e5 m/s (diamond: 18000)");
    if (cl->count() > 0 && !(args->ct_m_s >= args->cl_m_s / 100.0))
      throw InputError("--ct", "below --cl / 100 (a Poisson ratio above 0.49995): no solid");
    if (cl->count() > 0) {
      try {
        dsp::validate_plate(plate);
      } catch (const InputError& e) {
        const std::string what = e.what();
        const std::string prefix = "plate: ";
        throw InputError("--cl/--ct",
                         what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
      }
    }
    if (!args->force && args->f_max_hz * plate.thickness_m / plate.ct_m_s > kMaxFdOverCt)
      throw InputError(
          cl->count() > 0 ? "--ct" : "--material",
          fmt::format("f_max x thickness / cT = {:.3g} shear half-wavelengths has "
                      "hundreds of modes and would run for minutes; at most {:.3g} "
                      "without --force",
                      args->f_max_hz * plate.thickness_m / plate.ct_m_s, kMaxFdOverCt));
    dsp::DispersionOptions options;
    options.f_min_hz = args->f_min_hz;
    options.f_max_hz = args->f_max_hz;
    options.n_freq = args->points;
    options.modes = args->modes;
    dsp::DispersionCurves curves;
    try {
      curves = dsp::rayleigh_lamb(plate, options);
    } catch (const InputError& e) {  // only the mode list is left unchecked here
      const std::string what = e.what();
      const std::string prefix = "dispersion options: ";
      throw InputError("--modes", what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
    }
    io::write_text(args->out, curves.to_csv());
    return 0;
  };
}

}  // namespace hvi::app
