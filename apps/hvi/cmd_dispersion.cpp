// hvi dispersion: Rayleigh-Lamb phase and group velocity curves of a plate,
// written as CSV f_hz,mode,phase_m_s,group_m_s (DESIGN.md).
#include <cmath>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "apps/hvi/commands.hpp"
#include "core/atomic_file.hpp"
#include "dsp/dispersion_request.hpp"

namespace hvi::app {

namespace {

// The request (its defaults and checks: dsp/dispersion_request.hpp) and what
// the command reads into it.
struct DispersionArgs {
  dsp::DispersionRequest request;
  std::string material;
  double cl_m_s = std::nan("");
  double ct_m_s = std::nan("");
  std::string out;
};

// How the request's checks name this command's options.
const dsp::DispersionOptionNames kNames{"--material",  "--cl",    "--ct",
                                        "--thickness", "--fmin",  "--fmax",
                                        "--points",    "--modes", "--force"};

}  // namespace

Runner add_dispersion(CLI::App& app) {
  auto args = std::make_shared<DispersionArgs>();
  dsp::DispersionRequest& r = args->request;
  CLI::App* cmd = app.add_subcommand(
      "dispersion",
      "Rayleigh-Lamb dispersion curves (phase and group velocity) of an isotropic plate");
  CLI::Option* material =
      cmd->add_option("--material", args->material, "material name (data/materials/NAME.toml)");
  cmd->add_option("--thickness", r.thickness_m, "plate thickness in m, e.g. 0.002")->required();
  cmd->add_option("--fmin", r.f_min_hz, "lowest frequency in Hz")->capture_default_str();
  cmd->add_option("--fmax", r.f_max_hz, "highest frequency in Hz")->capture_default_str();
  cmd->add_option("--points", r.points, "number of linearly spaced frequencies")
      ->capture_default_str();
  CLI::Option* cl = cmd->add_option("--cl", args->cl_m_s, "longitudinal speed in m/s (with --ct)");
  CLI::Option* ct = cmd->add_option("--ct", args->ct_m_s, "shear speed in m/s (with --cl)");
  cmd->add_option("--modes", r.modes, "modes to compute, e.g. S0,A0,A1")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output CSV (f_hz,mode,phase_m_s,group_m_s)")->required();
  cmd->add_flag("--force", r.force,
                fmt::format("allow more than {} points or f_max x thickness above {:g} MHz mm",
                            dsp::kMaxDispersionPoints, dsp::kMaxFd_hz_m * 1e-3));
  cl->excludes(material);
  ct->excludes(material);

  return [args, material, cl, ct] {
    dsp::DispersionRequest& request = args->request;
    if (material->count() > 0) request.material = args->material;
    if (cl->count() > 0) request.cl_m_s = args->cl_m_s;
    if (ct->count() > 0) request.ct_m_s = args->ct_m_s;
    const dsp::DispersionCurves curves = dsp::dispersion_curves(request, kNames);
    io::write_text(args->out, curves.to_csv());
    return 0;
  };
}

}  // namespace hvi::app
