// Traces, sensors and arrivals: the TraceSet class and the readers and writers
// of the command (TRACES is a traces CSV or HDF5, a simulator gauges.h5 or a
// Vallen .tradb; SENSORS a CSV, a .vaex or a gauges.h5).
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>
#include <pybind11/stl.h>

#include "apps/hvi/inputs.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "python/convert.hpp"

namespace hvi::python {

namespace {

TraceSet make_trace_set(const py::dict& traces, double dt_s, double t0_s, py::object trigger_s) {
  const std::string where = "TraceSet";
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw InputError(where, fmt::format("dt_s must be positive and finite, got {}", dt_s));
  if (!std::isfinite(t0_s)) throw InputError(where, "t0_s must be finite");
  TraceSet set;
  set.dt_s = dt_s;
  set.t0_s = t0_s;
  std::set<std::string> ids;
  for (const auto& [key, value] : traces) {
    if (!py::isinstance<py::str>(key)) throw InputError(where, "trace ids must be strings");
    Trace t;
    t.id = key.cast<std::string>();
    io::check_id(t.id, where);
    t.samples = to_vector(value, "trace '" + t.id + "'");
    if (!set.traces.empty() && t.samples.size() != set.traces.front().samples.size())
      throw InputError(where,
                       fmt::format("trace '{}' has {} samples, '{}' {}", t.id, t.samples.size(),
                                   set.traces.front().id, set.traces.front().samples.size()));
    ids.insert(t.id);
    set.traces.push_back(std::move(t));
  }
  if (!trigger_s.is_none()) {
    for (const auto& [key, value] : trigger_s.cast<py::dict>()) {
      const std::string id = py::str(key);
      auto it = std::find_if(set.traces.begin(), set.traces.end(),
                             [&](const Trace& t) { return t.id == id; });
      if (it == set.traces.end()) throw InputError(where, "trigger_s names no trace '" + id + "'");
      if (!value.is_none()) it->trigger_s = value.cast<double>();
    }
  }
  return set;
}

const Trace& trace_of(const TraceSet& set, const std::string& id) {
  const Trace* t = set.find(id);
  if (!t) throw py::key_error(id);
  return *t;
}

std::vector<double> times(const TraceSet& set) {
  std::vector<double> t(set.samples());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = set.time(k);
  return t;
}

TraceSet read_traces(py::handle path, const std::string& trai) {
  if (!py::isinstance<py::str>(path) && py::isinstance<py::sequence>(path)) {
    std::vector<std::string> paths;
    for (py::handle p : path) paths.push_back(path_of(p, "read_traces"));
    py::gil_scoped_release release;
    return app::load_traces(paths, trai);
  }
  const std::string file = path_of(path, "read_traces");
  py::gil_scoped_release release;
  return app::load_traces(file, trai);
}

std::vector<Sensor> read_sensors(py::handle path) {
  const std::string file = path_of(path, "read_sensors");
  py::gil_scoped_release release;
  // A Vallen acquisition file stands for the VisualAE setup beside it, as in the command.
  if (app::has_suffix(file, ".tradb") || app::has_suffix(file, ".pridb"))
    return app::sensors_for("", file, "read_sensors");
  return app::load_sensors(file);
}

}  // namespace

void init_io(py::module_& m) {
  py::class_<TraceSet>(m, "TraceSet", R"(Channels on one time base, t_k = t0_s + k dt_s.

TraceSet(traces, dt_s, t0_s=0.0, trigger_s=None): traces maps ids to 1-D arrays of one
length; trigger_s optionally maps ids to the hardware trigger time of that channel
(a Vallen record's pre-trigger end: the samples before it hold noise only).
A two-face gauge is two channels "<id>.top" and "<id>.bottom".)")
      .def(py::init(&make_trace_set), py::arg("traces"), py::arg("dt_s"), py::arg("t0_s") = 0.0,
           py::arg("trigger_s") = py::none())
      .def_readonly("t0_s", &TraceSet::t0_s)
      .def_readonly("dt_s", &TraceSet::dt_s)
      .def_property_readonly("n_samples", &TraceSet::samples)
      .def_property_readonly("ids",
                             [](const TraceSet& s) {
                               std::vector<std::string> ids;
                               for (const auto& t : s.traces) ids.push_back(t.id);
                               return ids;
                             })
      .def_property_readonly(
          "time_s", [](const TraceSet& s) { return to_numpy(times(s)); }, "the time of each sample")
      .def_property_readonly(
          "trigger_s",
          [](const TraceSet& s) {
            py::dict d;
            for (const auto& t : s.traces)
              d[py::str(t.id)] = t.trigger_s ? py::object(py::float_(*t.trigger_s)) : py::none();
            return d;
          },
          "id -> the record's stated trigger time, or None")
      .def_property_readonly(
          "data",
          [](const TraceSet& s) {
            std::vector<double> all;
            all.reserve(s.traces.size() * s.samples());
            for (const auto& t : s.traces)
              all.insert(all.end(), t.samples.begin(), t.samples.end());
            return to_numpy(std::move(all), s.traces.size(), s.samples());
          },
          "all channels as one (channels x samples) array, in the order of ids")
      .def(
          "__getitem__",
          [](const TraceSet& s, const std::string& id) {
            return to_numpy(trace_of(s, id).samples);
          },
          "the samples of one channel (a copy)")
      .def("__contains__",
           [](const TraceSet& s, const std::string& id) { return s.find(id) != nullptr; })
      .def("__len__", [](const TraceSet& s) { return s.traces.size(); })
      .def(
          "__iter__",
          [](const TraceSet& s) {
            py::list ids;
            for (const auto& t : s.traces) ids.append(t.id);
            return py::iter(ids);
          },
          "the ids")
      .def(
          "to_dict",
          [](const TraceSet& s) {
            py::dict d;
            for (const auto& t : s.traces) d[py::str(t.id)] = to_numpy(t.samples);
            return d;
          },
          "id -> samples (copies)")
      .def("__repr__", [](const TraceSet& s) {
        return fmt::format("<hvi.TraceSet {} channels x {} samples, dt {:g} s, t0 {:g} s>",
                           s.traces.size(), s.samples(), s.dt_s, s.t0_s);
      });

  m.def("read_traces", &read_traces, py::arg("path"), py::arg("trai") = "",
        R"(Reads TRACES as `hvi pick TRACES` does: a traces CSV or HDF5 (.h5/.hdf5), a
simulator gauges.h5, or a Vallen .tradb (trai selects records, e.g. "1-4"); a list of
CSV/HDF5 files sharing one time base is merged. Returns a TraceSet.)");
  m.def(
      "_read_sensors", [](py::handle path) { return sensors_dict(read_sensors(path)); },
      py::arg("path"));
  m.def(
      "_read_arrivals",
      [](py::handle path) {
        const std::string file = path_of(path, "read_arrivals");
        std::vector<Arrival> a;
        {
          py::gil_scoped_release release;
          a = io::read_arrivals(file);
        }
        return arrivals_dict(a);
      },
      py::arg("path"));
  m.def(
      "write_traces",
      [](py::handle path, const TraceSet& traces) {
        const std::string file = path_of(path, "write_traces");
        py::gil_scoped_release release;
        io::write_traces(file, traces);
      },
      py::arg("path"), py::arg("traces"),
      "Writes a traces CSV, or HDF5 for a .h5/.hdf5 name (atomically: temporary name, rename).");
  m.def(
      "_write_sensors",
      [](py::handle path, py::handle ids, py::handle y, py::handle z) {
        const std::string file = path_of(path, "write_sensors");
        const auto sensors = to_sensors(ids, y, z, "sensors");
        py::gil_scoped_release release;
        io::write_sensors(file, sensors);
      },
      py::arg("path"), py::arg("id"), py::arg("y_m"), py::arg("z_m"));
  m.def(
      "_write_arrivals",
      [](py::handle path, py::handle ids, py::handle t, py::handle q) {
        const std::string file = path_of(path, "write_arrivals");
        const auto arrivals = to_arrivals(ids, t, q, "arrivals");
        py::gil_scoped_release release;
        io::write_arrivals(file, arrivals);
      },
      py::arg("path"), py::arg("id"), py::arg("arrival_s"), py::arg("quality"));
  m.def(
      "_check_traces_match_sensors",
      [](const TraceSet& traces, py::handle ids, py::handle y, py::handle z,
         const std::string& where) {
        io::check_traces_match_sensors(traces, to_sensors(ids, y, z, "sensors"), where);
      },
      py::arg("traces"), py::arg("id"), py::arg("y_m"), py::arg("z_m"), py::arg("where"));
}

}  // namespace hvi::python
