// Eq. 18 travel-time model: closed forms, derivatives, table validation.
#include "locate/travel_time.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"

namespace hvi::locate {
namespace {

TEST(TravelTime, WithoutProfileIsEq19) {
  const TravelTimeModel m;
  EXPECT_FALSE(m.has_near_field());
  EXPECT_DOUBLE_EQ(m.time_s(0.1, 1.0 / 5300.0), 0.1 / 5300.0);
  EXPECT_DOUBLE_EQ(m.dtime_dd(0.1, 2e-4), 2e-4);
  EXPECT_DOUBLE_EQ(m.dtime_ds(0.1), 0.1);
}

TEST(TravelTime, ConstantProfileGivesTwoStraightLegs) {
  // v_HVI = 6600 m/s up to R = 8 mm, then the plate speed.
  const TravelTimeModel m(ShockSpeedProfile{{0.0, 0.008}, {6600.0, 6600.0}});
  const double s = 1.0 / 5300.0;
  EXPECT_NEAR(m.time_s(0.004, s), 0.004 / 6600.0, 1e-18);
  EXPECT_NEAR(m.time_s(0.1, s), 0.008 / 6600.0 + 0.092 * s, 1e-18);
  EXPECT_DOUBLE_EQ(m.dtime_ds(0.1), 0.092);
  EXPECT_DOUBLE_EQ(m.dtime_ds(0.005), 0.0);
}

TEST(TravelTime, LinearProfileMatchesQuadratureAndDerivatives) {
  // Paper Figure 3(b): about 6600 m/s at the spot, 5300 m/s at 8 mm.
  const TravelTimeModel m(ShockSpeedProfile{{0.0, 0.002, 0.008}, {6600.0, 6000.0, 5300.0}});
  const double s = 1.0 / 5300.0;
  auto v = [](double r) {
    return r < 0.002 ? 6600.0 - 600.0 * r / 0.002 : 6000.0 - 700.0 * (r - 0.002) / 0.006;
  };
  for (double d : {0.001, 0.0021, 0.005, 0.0079, 0.02}) {
    // Simpson quadrature of 1/v on [0, min(d, R)], 20000 intervals.
    const double b = std::min(d, 0.008);
    const int n = 20000;
    double acc = 1.0 / v(0.0) + 1.0 / v(b);
    for (int k = 1; k < n; ++k) acc += (k % 2 ? 4.0 : 2.0) / v(b * k / n);
    const double expected = acc * b / (3.0 * n) + std::max(d - 0.008, 0.0) * s;
    EXPECT_NEAR(m.time_s(d, s), expected, 1e-15) << d;
    const double h = 1e-7;
    const double numeric = (m.time_s(d + h, s) - m.time_s(d - h, s)) / (2 * h);
    EXPECT_NEAR(m.dtime_dd(d, s), numeric, 1e-7 * numeric) << d;
  }
}

TEST(TravelTime, RejectsBadTables) {
  EXPECT_THROW(TravelTimeModel(ShockSpeedProfile{{0.0, 0.008}, {6600.0}}), InputError);
  EXPECT_THROW(TravelTimeModel(ShockSpeedProfile{{0.0, 0.0}, {6600.0, 5300.0}}), InputError);
  EXPECT_THROW(TravelTimeModel(ShockSpeedProfile{{0.0, 0.008}, {0.0, 5300.0}}), InputError);
  EXPECT_THROW(TravelTimeModel(ShockSpeedProfile{{0.0, 0.008}, {NAN, 5300.0}}), InputError);
  EXPECT_THROW(TravelTimeModel(ShockSpeedProfile{{0.0}, {6600.0}}), InputError);
}

TEST(TravelTime, ReadsCsvAndNamesTheBadLine) {
  const auto dir = std::filesystem::temp_directory_path() / "hvi_locate_tt";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "ok.csv");
    f << "r_m,speed_m_s\n0,6600\n0.008,5300\n";
  }
  const auto p = read_shock_speed_profile(dir / "ok.csv");
  ASSERT_EQ(p.r_m.size(), 2u);
  EXPECT_DOUBLE_EQ(p.speed_m_s[1], 5300.0);
  {
    std::ofstream f(dir / "bad.csv");
    f << "r_m,speed_m_s\n0,6600\n0.008,fast\n";
  }
  try {
    read_shock_speed_profile(dir / "bad.csv");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hvi::locate
