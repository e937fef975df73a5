#include "locate/option_bounds.hpp"

#include <cmath>

#include <fmt/core.h>

#include "core/error.hpp"

namespace hvi::locate {

bool NumberRange::contains(double value) const {
  return std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
}

std::string out_of_range(const NumberRange& range, std::string_view shown) {
  return fmt::format("expected a number in {}{:g}, {:g}], got {}", range.lo_open ? "(" : "[",
                     range.lo, range.hi, shown);
}

void check_in_range(double value, const NumberRange& range, const std::string& name) {
  if (!range.contains(value)) throw InputError(name, out_of_range(range, fmt::format("{}", value)));
}

void check_region(const Region& r, const RegionNames& n) {
  if (!(r.y_max_m > r.y_min_m) || !(r.z_max_m > r.z_min_m))
    throw InputError(n.option,
                     fmt::format("needs {} < {} and {} < {}", n.y_min, n.y_max, n.z_min, n.z_max));
  constexpr double kMaxSide_m = 20.0, kMaxOffset_m = 100.0;
  if (r.y_max_m - r.y_min_m > kMaxSide_m || r.z_max_m - r.z_min_m > kMaxSide_m ||
      std::abs(r.y_min_m) > kMaxOffset_m || std::abs(r.y_max_m) > kMaxOffset_m ||
      std::abs(r.z_min_m) > kMaxOffset_m || std::abs(r.z_max_m) > kMaxOffset_m)
    throw InputError(n.option, "spans more than a plate's 20 m (the values are in metres)");
}

}  // namespace hvi::locate
