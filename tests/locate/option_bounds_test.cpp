// Bounds of the locate options (locate/option_bounds.hpp): one rule for
// `hvi locate` and hvi.locate(), each naming its own options.
#include "locate/option_bounds.hpp"

#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace hvi::locate {
namespace {

std::string region_refusal(const Region& r, const RegionNames& n) {
  try {
    check_region(r, n);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionBounds, Ranges) {
  EXPECT_FALSE(kPixelRange_m.contains(0.0));
  EXPECT_TRUE(kPixelRange_m.contains(1.0));
  EXPECT_FALSE(kPixelRange_m.contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(kArrivalSigmaRange_s.contains(1e-12));
  EXPECT_FALSE(kArrivalSigmaRange_s.contains(1.1e-3));
  EXPECT_FALSE(kArrivalSigmaRange_s.contains(std::numeric_limits<double>::infinity()));
  EXPECT_EQ(out_of_range(kPixelRange_m, "'0'"), "expected a number in (0, 1], got '0'");
  try {
    check_in_range(1e-300, kArrivalSigmaRange_s, "sigma_t_s");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "sigma_t_s: expected a number in [1e-12, 0.001], got 1e-300");
  }
  EXPECT_NO_THROW(check_in_range(0.5, kPixelRange_m, "pixel_m"));
}

TEST(OptionBounds, Region) {
  const RegionNames cli{"--region", "YMIN", "YMAX", "ZMIN", "ZMAX"};
  const RegionNames py{"region", "y_min", "y_max", "z_min", "z_max"};
  EXPECT_EQ(region_refusal({0.0, 1.0, 0.0, 1.0}, cli), "");
  EXPECT_EQ(region_refusal({1.0, 0.0, 0.0, 1.0}, cli),
            "--region: needs YMIN < YMAX and ZMIN < ZMAX");
  EXPECT_EQ(region_refusal({0.0, 1.0, 1.0, 1.0}, py),
            "region: needs y_min < y_max and z_min < z_max");
  const std::string far = "--region: spans more than a plate's 20 m (the values are in metres)";
  EXPECT_EQ(region_refusal({0.0, 30.0, 0.0, 1.0}, cli), far);
  EXPECT_EQ(region_refusal({99.0, 101.0, 0.0, 1.0}, cli), far);
  EXPECT_EQ(region_refusal({-1e300, 1e300, -1.0, 1.0}, cli), far);
}

}  // namespace
}  // namespace hvi::locate
