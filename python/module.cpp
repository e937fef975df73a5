// hvi._hvi: the compiled half of the hvi Python package (python/hvi/__init__.py
// is the other). Errors keep the command's split: bad input (hvi::InputError)
// is a ValueError, a failed write (hvi::WriteError) an OSError, a computation
// that cannot go on (hvi::NumericalError) a RuntimeError; each carries the
// one-line message `hvi` would print after "hvi: error: ".
#include <glog/logging.h>
#include <pybind11/pybind11.h>

#include "core/error.hpp"
#include "python/convert.hpp"

PYBIND11_MODULE(_hvi, m) {
  namespace py = pybind11;
  m.doc() = "hvi: hypervelocity impact simulation, guided-wave analysis and impact location";
  m.attr("__version__") = HVI_VERSION;
  // Ceres reports through glog; results and warnings come back as Python
  // objects, so glog stays quiet below FATAL (as in the command).
  FLAGS_minloglevel = google::GLOG_FATAL;
  py::register_exception<hvi::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<hvi::WriteError>(m, "WriteError", PyExc_OSError);
  py::register_exception<hvi::NumericalError>(m, "NumericalError", PyExc_RuntimeError);
  hvi::python::init_io(m);
  hvi::python::init_dispersion(m);
  hvi::python::init_signal(m);
  hvi::python::init_locate(m);
  hvi::python::init_simulate(m);
}
