// Impact location: sensors and arrivals in, the Summary of locate/locator.hpp
// out as the dict `hvi locate` writes to location.json (same keys and numbers),
// plus the image and the (y, z) covariance as arrays. The options are the
// command's, checked by the same library rule (locate/option_bounds.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <pybind11/stl.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "locate/locator.hpp"
#include "locate/option_bounds.hpp"
#include "python/convert.hpp"

namespace hvi::python {

namespace {

locate::Region parse_region(py::handle region) {
  const std::vector<double> v = to_vector(region, "region");
  if (v.size() != 4 || !std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }))
    throw InputError("region", "expected 4 finite numbers (y_min, y_max, z_min, z_max)");
  const locate::Region r{v[0], v[1], v[2], v[3]};
  locate::check_region(r, {"region", "y_min", "y_max", "z_min", "z_max"});
  return r;
}

locate::ShockSpeedProfile parse_near_field(py::handle near_field) {
  if (py::isinstance<py::tuple>(near_field) || py::isinstance<py::list>(near_field)) {
    const auto seq = py::reinterpret_borrow<py::sequence>(near_field);
    if (seq.size() != 2) throw InputError("near_field", "expected (r_m, speed_m_s) or a CSV file");
    return {to_vector(seq[0], "near_field r_m"), to_vector(seq[1], "near_field speed_m_s")};
  }
  return locate::read_shock_speed_profile(path_of(near_field, "near_field"));
}

py::dict run_locate(py::handle sensor_ids, py::handle y_m, py::handle z_m, py::handle arrival_ids,
                    py::handle arrival_s, py::handle quality, std::optional<double> speed_m_s,
                    py::handle region, std::optional<double> pixel_m, const std::string& fusion,
                    const std::string& loss, double sigma_t_s, py::handle near_field, bool screen,
                    int threads, bool force, const std::string& sensors_where,
                    const std::string& arrivals_where) {
  const auto sensors = to_sensors(sensor_ids, y_m, z_m, sensors_where);
  const auto arrivals = to_arrivals(arrival_ids, arrival_s, quality, arrivals_where);
  locate::Options opt;
  opt.speed_m_s = speed_m_s;
  if (!region.is_none()) opt.region = parse_region(region);
  if (pixel_m) {
    locate::check_in_range(*pixel_m, locate::kPixelRange_m, "pixel_m");
    opt.pixel_m = pixel_m;
  }
  if (fusion == "sum")
    opt.fusion = locate::Fusion::sum;
  else if (fusion == "product")
    opt.fusion = locate::Fusion::product;
  else
    throw InputError("fusion", "expected 'sum' or 'product', got '" + fusion + "'");
  if (loss == "huber")
    opt.loss = locate::Loss::huber;
  else if (loss == "cauchy")
    opt.loss = locate::Loss::cauchy;
  else if (loss == "none")
    opt.loss = locate::Loss::none;
  else
    throw InputError("loss", "expected huber, cauchy or none, got '" + loss + "'");
  locate::check_in_range(sigma_t_s, locate::kArrivalSigmaRange_s, "sigma_t_s");
  opt.uncertainty.sigma_full_quality_s = sigma_t_s;
  opt.uncertainty.sigma_max_s = std::max(opt.uncertainty.sigma_max_s, sigma_t_s);
  if (!near_field.is_none()) opt.near_field = parse_near_field(near_field);
  opt.screening.reject_outliers = screen;
  if (threads < 0 || threads > 1024)
    throw InputError("threads", fmt::format("expected 0..1024 (0: all cores), got {}", threads));
  opt.threads = threads;
  if (force) opt.max_sensors = std::numeric_limits<std::size_t>::max();
  opt.sensors_where = sensors_where;
  opt.arrivals_where = arrivals_where;

  locate::Summary s;
  {
    py::gil_scoped_release release;
    s = locate::locate(sensors, arrivals, opt);
  }
  py::dict out = to_python(locate::to_json(s));
  // Extensions beyond location.json, as arrays.
  const locate::Grid& g = s.image.grid;
  py::array_t<float> image({static_cast<py::ssize_t>(g.nz), static_cast<py::ssize_t>(g.ny)});
  std::copy(s.image.values.begin(), s.image.values.end(), image.mutable_data());
  out["image"] = image;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto finite = [&](double v) { return std::isfinite(v) ? v : nan; };
  const double sy = finite(s.sigma_y_m), sz = finite(s.sigma_z_m), cyz = finite(s.cov_yz_m2);
  out["covariance_m2"] = to_numpy({sy * sy, cyz, cyz, sz * sz}, 2, 2);
  out["residuals_s"] = to_numpy(s.residuals_s);
  return out;
}

}  // namespace

void init_locate(py::module_& m) {
  m.def("_locate", &run_locate, py::arg("sensor_ids"), py::arg("y_m"), py::arg("z_m"),
        py::arg("arrival_ids"), py::arg("arrival_s"), py::arg("quality"), py::arg("speed_m_s"),
        py::arg("region"), py::arg("pixel_m"), py::arg("fusion"), py::arg("loss"),
        py::arg("sigma_t_s"), py::arg("near_field"), py::arg("screen"), py::arg("threads"),
        py::arg("force"), py::arg("sensors_where"), py::arg("arrivals_where"));
}

}  // namespace hvi::python
