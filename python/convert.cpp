#include "python/convert.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace hvi::python {

py::array_t<double> to_numpy(std::vector<double>&& values, std::size_t rows, std::size_t cols) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  const auto r = static_cast<py::ssize_t>(rows), c = static_cast<py::ssize_t>(cols);
  const auto item = static_cast<py::ssize_t>(sizeof(double));
  return py::array_t<double>({r, c}, {c * item, item}, owned->data(), owner);
}

py::array_t<double> to_numpy(std::vector<double>&& values) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(), owner);
}

py::array_t<double> to_numpy(const std::vector<double>& values) {
  return to_numpy(std::vector<double>(values));
}

std::vector<double> to_vector(py::handle object, const std::string& what) {
  if (object.is_none() || py::isinstance<py::str>(object) || py::isinstance<py::bytes>(object))
    throw InputError(what, "expected an array of numbers");
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!a) throw InputError(what, "expected an array of numbers");
  if (a.ndim() != 1)
    throw InputError(what, fmt::format("expected a 1-D array, got {} dimensions", a.ndim()));
  return std::vector<double>(a.data(), a.data() + a.size());
}

py::object to_python(const nlohmann::json& value) {
  using T = nlohmann::json::value_t;
  switch (value.type()) {
    case T::boolean:
      return py::bool_(value.get<bool>());
    case T::number_integer:
      return py::int_(value.get<std::int64_t>());
    case T::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case T::number_float: {
      const double v = value.get<double>();
      if (!std::isfinite(v)) return py::none();
      return py::float_(v);
    }
    case T::string:
      return py::str(value.get_ref<const std::string&>());
    case T::array: {
      py::list out;
      for (const auto& item : value) out.append(to_python(item));
      return out;
    }
    case T::object: {
      py::dict out;
      for (const auto& [key, item] : value.items()) out[py::str(key)] = to_python(item);
      return out;
    }
    default:
      return py::none();
  }
}

std::string path_of(py::handle object, const std::string& what) {
  try {
    py::object path = py::module_::import("os").attr("fspath")(object);
    if (!py::isinstance<py::str>(path)) throw InputError(what, "expected a file name (str)");
    return path.cast<std::string>();
  } catch (const py::error_already_set&) {
    throw InputError(what, "expected a file name (str or os.PathLike)");
  }
}

std::vector<std::string> to_strings(py::handle object, const std::string& what) {
  if (py::isinstance<py::str>(object))
    throw InputError(what, "expected a sequence of ids, got one string");
  std::vector<std::string> out;
  try {
    for (py::handle item : py::iter(object)) {
      if (!py::isinstance<py::str>(item))
        throw InputError(what, "expected ids as strings, got " +
                                   std::string(py::str(item.get_type().attr("__name__"))));
      out.push_back(item.cast<std::string>());
    }
  } catch (const py::error_already_set&) {
    throw InputError(what, "expected a sequence of ids");
  }
  return out;
}

std::vector<Sensor> to_sensors(py::handle ids, py::handle y_m, py::handle z_m,
                               const std::string& what) {
  const auto id = to_strings(ids, what + " id");
  const auto y = to_vector(y_m, what + " y_m");
  const auto z = to_vector(z_m, what + " z_m");
  if (y.size() != id.size() || z.size() != id.size())
    throw InputError(what, fmt::format("id, y_m and z_m differ in length ({}, {}, {})", id.size(),
                                       y.size(), z.size()));
  std::vector<Sensor> out;
  for (std::size_t i = 0; i < id.size(); ++i) out.push_back({id[i], y[i], z[i]});
  return out;
}

py::dict sensors_dict(const std::vector<Sensor>& sensors) {
  py::list ids;
  std::vector<double> y, z;
  for (const auto& s : sensors) {
    ids.append(s.id);
    y.push_back(s.y_m);
    z.push_back(s.z_m);
  }
  py::dict out;
  out["id"] = ids;
  out["y_m"] = to_numpy(std::move(y));
  out["z_m"] = to_numpy(std::move(z));
  return out;
}

std::vector<Arrival> to_arrivals(py::handle ids, py::handle arrival_s, py::handle quality,
                                 const std::string& what) {
  const auto id = to_strings(ids, what + " id");
  const auto t = to_vector(arrival_s, what + " arrival_s");
  const auto q = to_vector(quality, what + " quality");
  if (t.size() != id.size() || q.size() != id.size())
    throw InputError(what, fmt::format("id, arrival_s and quality differ in length ({}, {}, {})",
                                       id.size(), t.size(), q.size()));
  std::vector<Arrival> out;
  for (std::size_t i = 0; i < id.size(); ++i) {
    Arrival a{id[i], std::nullopt, q[i]};
    // NaN is "no pick" (the CSV's empty cell); an infinite time is bad input for the join.
    if (!std::isnan(t[i])) a.arrival_s = t[i];
    out.push_back(a);
  }
  return out;
}

py::dict arrivals_dict(const std::vector<Arrival>& arrivals) {
  py::list ids;
  std::vector<double> t, q;
  for (const auto& a : arrivals) {
    ids.append(a.id);
    t.push_back(a.arrival_s.value_or(std::numeric_limits<double>::quiet_NaN()));
    q.push_back(a.quality);
  }
  py::dict out;
  out["id"] = ids;
  out["arrival_s"] = to_numpy(std::move(t));
  out["quality"] = to_numpy(std::move(q));
  return out;
}

}  // namespace hvi::python
