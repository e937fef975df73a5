// Signal processing on NumPy traces: the Morlet scalogram, the first-arrival
// pickers (every `hvi pick --method`), the S0/A0 mode split.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>
#include <pybind11/stl.h>

#include "core/error.hpp"
#include "dsp/mode_split.hpp"
#include "dsp/morlet.hpp"
#include "dsp/pickers.hpp"
#include "python/convert.hpp"

namespace hvi::python {

namespace {

py::dict scalogram(py::handle x, double dt_s, std::optional<double> f_min_hz,
                   std::optional<double> f_max_hz, std::size_t n_freq, bool log_spacing,
                   double omega0, bool band_limited, double accuracy, int threads, double t0_s) {
  const std::vector<double> samples = to_vector(x, "x");
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw InputError("dt_s", fmt::format("must be positive and finite, got {}", dt_s));
  dsp::MorletOptions o;
  // The band of `hvi analyze` unless given: 10 kHz to 2 MHz, at most 0.45 of the rate.
  o.f_min_hz = f_min_hz.value_or(10e3);
  o.f_max_hz = f_max_hz.value_or(std::min(2e6, 0.45 / dt_s));
  o.n_freq = n_freq;
  o.log_spacing = log_spacing;
  o.omega0 = omega0;
  o.band_limited = band_limited;
  o.accuracy = accuracy;
  o.threads = threads;
  dsp::Scalogram s;
  {
    py::gil_scoped_release release;
    s = dsp::scalogram(samples, dt_s, o);
  }
  std::vector<double> t(s.n_time);
  for (std::size_t k = 0; k < s.n_time; ++k) t[k] = t0_s + static_cast<double>(k) * dt_s;
  py::dict out;
  const std::size_t rows = s.n_freq();
  out["magnitude"] = to_numpy(std::move(s.magnitude), rows, s.n_time);
  out["f_hz"] = to_numpy(std::move(s.f_hz));
  out["time_s"] = to_numpy(std::move(t));
  out["coi_begin"] = py::array_t<std::size_t>(static_cast<py::ssize_t>(rows), s.coi_begin.data());
  out["coi_end"] = py::array_t<std::size_t>(static_cast<py::ssize_t>(rows), s.coi_end.data());
  return out;
}

using Span = std::optional<std::pair<double, double>>;

void bind_pick_options(py::module_& m) {
  using O = dsp::PickOptions;
  py::class_<O>(m, "PickOptions", R"(Options of the first-arrival pickers (dsp/pickers.hpp).

method: threshold-cfd (default), threshold-aic, threshold, sta-lta, aic or hinkley, as
`hvi pick --method`. Times in s, band_hz and noise_span_s as (lo, hi) or None. The
command's flags map to fields: --band -> band_hz, --pre-trigger -> pre_trigger_s,
--hit-factor -> hit_factor, --sta -> sta_s, --lta -> lta_s, --aic-window -> aic_window_s,
--screen-s0 -> screen_s0, --min-quality -> min_quality.)")
      .def(py::init<>())
      .def_property(
          "method", [](const O& o) { return dsp::to_string(o.method); },
          [](O& o, const std::string& name) { o.method = dsp::parse_pick_method(name); })
      .def_readwrite("pre_trigger_s", &O::pre_trigger_s)
      .def_readwrite("noise_span_s", &O::noise_span_s)
      .def_readwrite("noise_guard_s", &O::noise_guard_s)
      .def_readwrite("excursion_ratio", &O::excursion_ratio)
      .def_property(
          "band_hz", [](const O& o) { return o.band_hz; },
          [](O& o, const Span& band) {
            // The command's check (--band): the filter needs 0 < lo < hi.
            if (band && (!std::isfinite(band->first) || !std::isfinite(band->second) ||
                         !(band->first > 0.0) || !(band->second > band->first)))
              throw InputError("band_hz", "expected 0 < LO < HI (Hz)");
            o.band_hz = band;
          })
      .def_readwrite("hit_factor", &O::hit_factor)
      .def_readwrite("cfd_fraction", &O::cfd_fraction)
      .def_readwrite("threshold_factor", &O::threshold_factor)
      .def_readwrite("sta_s", &O::sta_s)
      .def_readwrite("lta_s", &O::lta_s)
      .def_readwrite("trigger_ratio", &O::trigger_ratio)
      .def_readwrite("aic_window_s", &O::aic_window_s)
      .def_readwrite("false_alarm", &O::false_alarm)
      .def_readwrite("screen_s0", &O::screen_s0)
      .def_readwrite("screen_fraction", &O::screen_fraction)
      .def_readwrite("screen_max_s", &O::screen_max_s)
      .def_readwrite("min_quality", &O::min_quality)
      .def_readwrite("noise_floor_fraction", &O::noise_floor_fraction)
      .def("__repr__", [](const O& o) {
        return fmt::format("<hvi.PickOptions method={}>", dsp::to_string(o.method));
      });
}

py::tuple pick_one(py::handle x, double dt_s, const dsp::PickOptions& options, double t0_s,
                   std::optional<double> trigger_s) {
  const std::vector<double> samples = to_vector(x, "x");
  dsp::Pick p;
  {
    py::gil_scoped_release release;
    p = dsp::pick_arrival(samples, t0_s, dt_s, options, trigger_s);
  }
  return py::make_tuple(p.arrival_s ? py::object(py::float_(*p.arrival_s)) : py::none(), p.quality);
}

// One gauge's two faces, split as the library splits a TraceSet.
py::tuple split_arrays(py::handle top, py::handle bottom) {
  TraceSet set;
  set.dt_s = 1.0;
  set.traces.push_back({"g.top", to_vector(top, "top"), std::nullopt});
  set.traces.push_back({"g.bottom", to_vector(bottom, "bottom"), std::nullopt});
  auto pairs = dsp::split_modes(set);
  return py::make_tuple(to_numpy(std::move(pairs.front().s0.samples)),
                        to_numpy(std::move(pairs.front().a0.samples)));
}

}  // namespace

void init_signal(py::module_& m) {
  m.def("_scalogram", &scalogram, py::arg("x"), py::arg("dt_s"), py::arg("f_min_hz"),
        py::arg("f_max_hz"), py::arg("n_freq"), py::arg("log_spacing"), py::arg("omega0"),
        py::arg("band_limited"), py::arg("accuracy"), py::arg("threads"), py::arg("t0_s"));
  m.def(
      "morlet_frequencies",
      [](double f_min_hz, double f_max_hz, std::size_t n_freq, bool log_spacing) {
        dsp::MorletOptions o;
        o.f_min_hz = f_min_hz;
        o.f_max_hz = f_max_hz;
        o.n_freq = n_freq;
        o.log_spacing = log_spacing;
        return to_numpy(dsp::morlet_frequencies(o));
      },
      py::arg("f_min_hz"), py::arg("f_max_hz"), py::arg("n_freq") = 300,
      py::arg("log_spacing") = true, "The analysis frequencies scalogram() uses.");

  bind_pick_options(m);
  m.def("pick_methods", [] {
    std::vector<std::string> names;
    for (auto method : {dsp::PickMethod::threshold_cfd, dsp::PickMethod::threshold_aic,
                        dsp::PickMethod::threshold, dsp::PickMethod::sta_lta, dsp::PickMethod::aic,
                        dsp::PickMethod::hinkley})
      names.push_back(dsp::to_string(method));
    return names;
  });
  m.def("_pick", &pick_one, py::arg("x"), py::arg("dt_s"), py::arg("options"), py::arg("t0_s"),
        py::arg("trigger_s"));
  m.def(
      "_pick_traces",
      [](const TraceSet& traces, const dsp::PickOptions& options) {
        std::vector<Arrival> a;
        {
          py::gil_scoped_release release;
          a = dsp::pick_arrivals(traces, options);
        }
        return arrivals_dict(a);
      },
      py::arg("traces"), py::arg("options"));
  m.def(
      "_screen_first_arrival",
      [](py::handle x, double dt_s, const dsp::PickOptions& options, double t0_s,
         std::optional<double> trigger_s) {
        const std::vector<double> samples = to_vector(x, "x");
        dsp::ScreenedTrace s;
        {
          py::gil_scoped_release release;
          s = dsp::screen_first_arrival(samples, t0_s, dt_s, options, trigger_s);
        }
        return py::make_tuple(to_numpy(std::move(s.samples)), s.start_s, s.end_s);
      },
      py::arg("x"), py::arg("dt_s"), py::arg("options"), py::arg("t0_s"), py::arg("trigger_s"));

  m.def("_split_modes", &split_arrays, py::arg("top"), py::arg("bottom"));
  m.def(
      "_split_modes_traces",
      [](const TraceSet& traces) {
        py::dict out;
        for (auto& p : dsp::split_modes(traces))
          out[py::str(p.id)] =
              py::make_tuple(to_numpy(std::move(p.s0.samples)), to_numpy(std::move(p.a0.samples)));
        return out;
      },
      py::arg("traces"));
  m.def("first_arrival_channels", &dsp::first_arrival_channels, py::arg("traces"),
        R"(One channel per gauge (id = gauge id): the S0 half of a two-face pair, the raw
trace otherwise; what the pickers (and `hvi pick`) see. Returns a TraceSet.)");
}

}  // namespace hvi::python
