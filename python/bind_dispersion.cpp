// Rayleigh-Lamb dispersion curves: hvi.dispersion() takes what `hvi dispersion`
// takes (a material name or both bulk speeds, the thickness, the band, the
// modes) and is bounded and checked the same way, so a slip such as a
// thickness in millimetres is a ValueError, not minutes of root finding.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <pybind11/stl.h>

#include "core/error.hpp"
#include "core/material.hpp"
#include "dsp/dispersion.hpp"
#include "python/convert.hpp"

namespace hvi::python {

namespace {

// The command's work bounds (apps/hvi/cmd_dispersion.cpp, with the timings there).
constexpr double kMaxFd_hz_m = 1e5;
constexpr double kMaxFdOverCt = kMaxFd_hz_m / 3100.0;
constexpr double kMinFd_hz_m = 1e-4;
constexpr std::size_t kMaxPoints = 200'000;

std::string strip(const std::string& what, const std::string& prefix) {
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

dsp::DispersionCurves dispersion(const std::optional<std::string>& material, double thickness_m,
                                 double f_min_hz, double f_max_hz, std::size_t points,
                                 std::optional<double> cl_m_s, std::optional<double> ct_m_s,
                                 const std::vector<std::string>& modes, bool force) {
  dsp::PlateElastic plate;
  plate.thickness_m = thickness_m;
  const bool speeds = cl_m_s || ct_m_s;
  if (material && speeds)
    throw InputError("material", "give a material or cl_m_s and ct_m_s, not both");
  if (material) {
    const Material mat = load_material(*material);
    plate.cl_m_s = mat.longitudinal_speed_m_s();
    plate.ct_m_s = mat.shear_speed_m_s();
  } else if (cl_m_s && ct_m_s) {
    plate.cl_m_s = *cl_m_s;
    plate.ct_m_s = *ct_m_s;
  } else if (cl_m_s) {
    throw InputError("ct_m_s", "required with cl_m_s (shear speed in m/s)");
  } else if (ct_m_s) {
    throw InputError("cl_m_s", "required with ct_m_s (longitudinal speed in m/s)");
  } else {
    throw InputError("material", "required (or give both cl_m_s and ct_m_s)");
  }
  if (!std::isfinite(thickness_m) || !(thickness_m > 0.0))
    throw InputError("thickness_m", fmt::format("must be positive (m), got {}", thickness_m));
  if (thickness_m > 0.1)
    throw InputError("thickness_m",
                     fmt::format("a thin plate is at most 0.1 m thick, got {} m (the value is in "
                                 "metres: 0.002 for 2 mm)",
                                 thickness_m));
  if (!std::isfinite(f_min_hz) || !(f_min_hz > 0.0))
    throw InputError("f_min_hz",
                     fmt::format("must be a positive frequency (Hz), got {}", f_min_hz));
  if (!std::isfinite(f_max_hz) || !(f_max_hz > f_min_hz))
    throw InputError("f_max_hz",
                     fmt::format("must exceed f_min_hz ({} Hz), got {}", f_min_hz, f_max_hz));
  if (points < 2 || points > 10'000'000)
    throw InputError("points", fmt::format("must be in [2, 1e7], got {}", points));
  if (!force && points > kMaxPoints)
    throw InputError("points",
                     fmt::format("{} points would take minutes (about {:.0f} s); "
                                 "at most {} without force=True",
                                 points, 1.9e-5 * static_cast<double>(points), kMaxPoints));
  if (!force && f_max_hz * thickness_m > kMaxFd_hz_m)
    throw InputError("f_max_hz", fmt::format("f_max x thickness = {:.4g} MHz mm has hundreds of "
                                             "modes and would run for minutes; at most {:g} MHz "
                                             "mm without force=True",
                                             f_max_hz * thickness_m * 1e-3, kMaxFd_hz_m * 1e-3));
  if (f_min_hz * thickness_m < kMinFd_hz_m)
    throw InputError("f_min_hz", fmt::format("f_min x thickness = {:.3g} Hz mm; the roots are "
                                             "degenerate below {:g} Hz mm (raise f_min_hz)",
                                             f_min_hz * thickness_m * 1e3, kMinFd_hz_m * 1e3));
  if (speeds) {
    if (!(plate.cl_m_s <= 1e5 && plate.ct_m_s <= 1e5))
      throw InputError("cl_m_s/ct_m_s",
                       "bulk speeds of a solid are below 1e5 m/s (diamond: 18000)");
    if (!(plate.ct_m_s >= plate.cl_m_s / 100.0))
      throw InputError("ct_m_s", "below cl_m_s / 100 (a Poisson ratio above 0.49995): no solid");
    try {
      dsp::validate_plate(plate);
    } catch (const InputError& e) {
      throw InputError("cl_m_s/ct_m_s", strip(e.what(), "plate: "));
    }
  }
  if (!force && f_max_hz * thickness_m / plate.ct_m_s > kMaxFdOverCt)
    throw InputError(speeds ? "ct_m_s" : "material",
                     fmt::format("f_max x thickness / cT = {:.3g} shear half-wavelengths has "
                                 "hundreds of modes and would run for minutes; at most {:.3g} "
                                 "without force=True",
                                 f_max_hz * thickness_m / plate.ct_m_s, kMaxFdOverCt));
  dsp::DispersionOptions options;
  options.f_min_hz = f_min_hz;
  options.f_max_hz = f_max_hz;
  options.n_freq = points;
  options.modes = modes;
  try {
    py::gil_scoped_release release;
    return dsp::rayleigh_lamb(plate, options);
  } catch (const InputError& e) {  // only the mode list is left unchecked here
    throw InputError("modes", strip(e.what(), "dispersion options: "));
  }
}

py::object mode_array(const std::vector<std::string>& names) {
  return py::module_::import("numpy").attr("array")(py::cast(names), "U");
}

// f as a float or an array: the velocity at each frequency, NaN where the mode
// does not propagate or outside the computed band.
py::object velocity(const dsp::DispersionCurves& c, const std::string& mode, py::handle f,
                    bool group) {
  auto at = [&](double x) { return group ? c.group_velocity(mode, x) : c.phase_velocity(mode, x); };
  if (py::isinstance<py::float_>(f) || py::isinstance<py::int_>(f))
    return py::float_(at(f.cast<double>()));
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(f);
  if (!a) throw InputError("f_hz", "expected a frequency or an array of frequencies");
  py::array_t<double> out(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
  const double* in = a.data();
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < a.size(); ++i) o[i] = at(in[i]);
  return out;
}

}  // namespace

void init_dispersion(py::module_& m) {
  using Curves = dsp::DispersionCurves;
  py::class_<Curves>(m, "DispersionCurves", R"(Sampled Rayleigh-Lamb curves of a plate.

f_hz, mode, phase_m_s, group_m_s: every point, mode by mode (the rows of the CSV
`hvi dispersion` writes); curve(mode) one mode's (f_hz, phase_m_s, group_m_s);
phase_velocity/group_velocity(mode, f_hz) interpolate (NaN where the mode does not
propagate).)")
      .def_property_readonly("f_hz",
                             [](const Curves& c) {
                               std::vector<double> v;
                               for (const auto& p : c.points()) v.push_back(p.f_hz);
                               return to_numpy(std::move(v));
                             })
      .def_property_readonly("mode",
                             [](const Curves& c) {
                               std::vector<std::string> v;
                               for (const auto& p : c.points()) v.push_back(p.mode);
                               return mode_array(v);
                             })
      .def_property_readonly("phase_m_s",
                             [](const Curves& c) {
                               std::vector<double> v;
                               for (const auto& p : c.points()) v.push_back(p.phase_m_s);
                               return to_numpy(std::move(v));
                             })
      .def_property_readonly("group_m_s",
                             [](const Curves& c) {
                               std::vector<double> v;
                               for (const auto& p : c.points()) v.push_back(p.group_m_s);
                               return to_numpy(std::move(v));
                             })
      .def_property_readonly("modes", &Curves::modes)
      .def_property_readonly("thickness_m", [](const Curves& c) { return c.plate().thickness_m; })
      .def_property_readonly("cl_m_s", [](const Curves& c) { return c.plate().cl_m_s; })
      .def_property_readonly("ct_m_s", [](const Curves& c) { return c.plate().ct_m_s; })
      .def(
          "curve",
          [](const Curves& c, const std::string& mode) {
            std::vector<double> f, cp, cg;
            for (const auto& p : c.curve(mode)) {
              f.push_back(p.f_hz);
              cp.push_back(p.phase_m_s);
              cg.push_back(p.group_m_s);
            }
            return py::make_tuple(to_numpy(std::move(f)), to_numpy(std::move(cp)),
                                  to_numpy(std::move(cg)));
          },
          py::arg("mode"), "(f_hz, phase_m_s, group_m_s) of one mode, sorted by f")
      .def(
          "phase_velocity",
          [](const Curves& c, const std::string& mode, py::handle f) {
            return velocity(c, mode, f, false);
          },
          py::arg("mode"), py::arg("f_hz"))
      .def(
          "group_velocity",
          [](const Curves& c, const std::string& mode, py::handle f) {
            return velocity(c, mode, f, true);
          },
          py::arg("mode"), py::arg("f_hz"))
      .def("cutoff_hz", &Curves::cutoff_hz, py::arg("mode"))
      .def("onset_hz", &Curves::onset_hz, py::arg("mode"))
      .def("to_csv", &Curves::to_csv, "the CSV `hvi dispersion` writes (f_hz,mode,phase_m_s,...)")
      .def("__len__", [](const Curves& c) { return c.points().size(); })
      .def("__repr__", [](const Curves& c) {
        std::string modes;
        for (const auto& name : c.modes()) modes += (modes.empty() ? "" : ",") + name;
        return fmt::format("<hvi.DispersionCurves {} points of {}, thickness {:g} m>",
                           c.points().size(), modes, c.plate().thickness_m);
      });

  m.def("dispersion", &dispersion, py::arg("material") = py::none(), py::kw_only(),
        py::arg("thickness_m"), py::arg("f_min_hz") = 1e3, py::arg("f_max_hz") = 2e6,
        py::arg("points") = 500, py::arg("cl_m_s") = py::none(), py::arg("ct_m_s") = py::none(),
        py::arg("modes") = dsp::DispersionOptions{}.modes, py::arg("force") = false,
        R"(Rayleigh-Lamb phase and group velocity of a free plate, as `hvi dispersion`:
material names data/materials/<name>.toml (or give both bulk speeds cl_m_s, ct_m_s),
points linearly spaced frequencies in [f_min_hz, f_max_hz]. The command's work bounds
apply unless force=True. Returns DispersionCurves.)");
  m.def("plate_speed", &dsp::plate_speed, py::arg("cl_m_s"), py::arg("ct_m_s"),
        "S0 at low frequency: 2 cT sqrt(1 - cT^2/cL^2)");
  m.def("rayleigh_speed", &dsp::rayleigh_speed, py::arg("cl_m_s"), py::arg("ct_m_s"));
  m.def(
      "material",
      [](const std::string& name) {
        const Material mat = load_material(name);
        py::dict d;
        d["name"] = mat.name;
        d["density_kg_m3"] = mat.density_kg_m3;
        d["shear_modulus_pa"] = mat.shear_modulus_pa;
        d["bulk_modulus_pa"] = mat.bulk_modulus_pa();
        d["poisson_ratio"] = mat.poisson_ratio();
        d["cl_m_s"] = mat.longitudinal_speed_m_s();
        d["ct_m_s"] = mat.shear_speed_m_s();
        d["plate_speed_m_s"] = mat.plate_speed_m_s();
        d["failure_stress_pa"] = mat.failure_stress_pa;
        return d;
      },
      py::arg("name"), "Elastic constants of data/materials/<name>.toml (and the bulk speeds).");
}

}  // namespace hvi::python
