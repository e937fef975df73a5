#pragma once
// Conversions shared by the binding files: NumPy arrays <-> std::vector, the
// libraries' JSON summaries -> Python objects, path-like arguments, and the
// TraceSet / sensors / arrivals value types.
//
// Why here: each binding file is compiled on its own (pybind11 is heavy), and
// all of them must turn a bad argument into the same hvi::InputError (a Python
// ValueError) the command would print for bad input.
#include <cstddef>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <nlohmann/json_fwd.hpp>

#include "core/types.hpp"

namespace hvi::python {

namespace py = pybind11;

// A float64 NumPy array that owns `values` (moved, not copied).
py::array_t<double> to_numpy(std::vector<double>&& values);
// Same, shaped rows x cols (row-major); values.size() must be rows * cols.
py::array_t<double> to_numpy(std::vector<double>&& values, std::size_t rows, std::size_t cols);
py::array_t<double> to_numpy(const std::vector<double>& values);

// A 1-D array of numbers (any sequence NumPy converts to float64), else
// InputError(what, ...). Values are not checked: the library does that.
std::vector<double> to_vector(py::handle object, const std::string& what);

// nlohmann::json -> dict/list/float/int/str/bool/None; a non-finite number is
// None, as json::dump writes it (so the dict equals json.load of the file).
py::object to_python(const nlohmann::json& value);

// A str or os.PathLike as a file name (os.fspath), else InputError(what, ...).
std::string path_of(py::handle object, const std::string& what);

// Ids as strings, else InputError(what, ...).
std::vector<std::string> to_strings(py::handle object, const std::string& what);

// Sensors from columns (ids, y_m, z_m of one length), as sensors.csv holds them.
std::vector<Sensor> to_sensors(py::handle ids, py::handle y_m, py::handle z_m,
                               const std::string& what);
// {"id": [...], "y_m": array, "z_m": array}, the columns of sensors.csv.
py::dict sensors_dict(const std::vector<Sensor>& sensors);

// Arrivals from columns (id, arrival_s with NaN for "no pick", quality).
std::vector<Arrival> to_arrivals(py::handle ids, py::handle arrival_s, py::handle quality,
                                 const std::string& what);
// {"id": [...], "arrival_s": array (NaN: no pick), "quality": array}.
py::dict arrivals_dict(const std::vector<Arrival>& arrivals);

// The module's parts, one per binding file.
void init_io(py::module_& m);
void init_dispersion(py::module_& m);
void init_signal(py::module_& m);
void init_locate(py::module_& m);
void init_simulate(py::module_& m);

}  // namespace hvi::python
