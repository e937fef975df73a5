// Rayleigh-Lamb dispersion curves: hvi.dispersion() takes what `hvi dispersion`
// takes (a material name or both bulk speeds, the thickness, the band, the
// modes) and is bounded and checked by the same library rule
// (dsp/dispersion_request.hpp), so a slip such as a thickness in millimetres is
// a ValueError, not minutes of root finding.
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <pybind11/stl.h>

#include "core/error.hpp"
#include "core/material.hpp"
#include "dsp/dispersion_request.hpp"
#include "python/convert.hpp"

namespace hvi::python {

namespace {

// How the request's checks (dsp/dispersion_request.hpp, the command's) name the arguments.
const dsp::DispersionOptionNames kNames{"material", "cl_m_s", "ct_m_s", "thickness_m", "f_min_hz",
                                        "f_max_hz", "points", "modes",  "force=True"};

dsp::DispersionCurves dispersion(const std::optional<std::string>& material, double thickness_m,
                                 double f_min_hz, double f_max_hz, std::size_t points,
                                 std::optional<double> cl_m_s, std::optional<double> ct_m_s,
                                 const std::vector<std::string>& modes, bool force) {
  dsp::DispersionRequest r;
  r.material = material;
  r.cl_m_s = cl_m_s;
  r.ct_m_s = ct_m_s;
  r.thickness_m = thickness_m;
  r.f_min_hz = f_min_hz;
  r.f_max_hz = f_max_hz;
  r.points = points;
  r.modes = modes;
  r.force = force;
  py::gil_scoped_release release;
  return dsp::dispersion_curves(r, kNames);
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
        py::arg("thickness_m"), py::arg("f_min_hz") = dsp::DispersionRequest{}.f_min_hz,
        py::arg("f_max_hz") = dsp::DispersionRequest{}.f_max_hz,
        py::arg("points") = dsp::DispersionRequest{}.points, py::arg("cl_m_s") = py::none(),
        py::arg("ct_m_s") = py::none(), py::arg("modes") = dsp::DispersionRequest{}.modes,
        py::arg("force") = false,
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
