#pragma once
// Bounds of the locate options a caller sets: the image region, the pixel and
// a quality-1 pick's standard deviation. Why here: one rule for `hvi locate`
// (and `hvi events`) and hvi.locate(), so the command and the Python module
// refuse the same values with the same words and cannot drift apart. Each
// caller names its own options: the command says "--region: ...", the module
// "region: ...".
#include <string>
#include <string_view>

#include "locate/delay_and_sum.hpp"

namespace hvi::locate {

// The numbers in [lo, hi], or (lo, hi] when lo_open.
struct NumberRange {
  double lo = 0.0, hi = 0.0;
  bool lo_open = false;
  bool contains(double value) const;  // false for NaN and infinities
};

// A pixel: positive and at most 1 m (a plate is metres, a pixel a fraction of it).
inline constexpr NumberRange kPixelRange_m{0.0, 1.0, true};
// A quality-1 pick's standard deviation, 1e-12 to 1e-3 s: below a picosecond
// no pick is timed, and chi2 overflows.
inline constexpr NumberRange kArrivalSigmaRange_s{1e-12, 1e-3, false};

// "expected a number in (0, 1], got SHOWN": how a value outside `range` is refused
// (SHOWN: the value as the caller was given it).
std::string out_of_range(const NumberRange& range, std::string_view shown);
// InputError(name, out_of_range(range, value)) unless range.contains(value).
void check_in_range(double value, const NumberRange& range, const std::string& name);

// The region option and its four bounds in a caller's words ("--region",
// "YMIN", ... or "region", "y_min", ...).
struct RegionNames {
  std::string option, y_min, y_max, z_min, z_max;
};
// InputError(names.option, ...) unless y_min < y_max and z_min < z_max and the
// region lies within a plate's 20 m side and 100 m of the origin (a larger one
// is almost surely millimetres typed as metres).
void check_region(const Region& region, const RegionNames& names);

}  // namespace hvi::locate
