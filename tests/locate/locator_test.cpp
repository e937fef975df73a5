// The locator facade: screening, hard cases, errors, ambiguity, near field, JSON.
#include "locate/locator.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "tests/locate/test_support.hpp"

namespace hvi::locate {
namespace {

using namespace testing;

Options fixed_speed() {
  Options o;
  o.speed_m_s = kSpeed;
  return o;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(Locator, ExactArrivalsPaperLayout) {
  const auto sensors = paper_sensors();
  for (auto [y, z] : {std::pair{0.021, 0.047}, {-0.08, 0.11}, {0.15, 0.12}, {0.0, -0.02}}) {
    const Summary s = locate(sensors, exact_arrivals(sensors, y, z), fixed_speed());
    EXPECT_NEAR(s.y_m, y, 1e-6);
    EXPECT_NEAR(s.z_m, z, 1e-6);
    EXPECT_EQ(s.sensors_used.size(), 4u);
    EXPECT_TRUE(s.sensors_rejected.empty());
    EXPECT_LT(std::hypot(s.image_peak.y_m - y, s.image_peak.z_m - z), 2e-3);
  }
}

TEST(Locator, AutoSpeedRecoversSpeedAndSpot) {
  const auto sensors = ring_sensors(6, 0.15);
  const Summary s = locate(sensors, exact_arrivals(sensors, 0.04, -0.03, 5600.0), Options{});
  EXPECT_TRUE(s.speed_estimated);
  EXPECT_NEAR(s.speed_m_s, 5600.0, 1e-3);
  EXPECT_NEAR(s.y_m, 0.04, 1e-6);
  EXPECT_NEAR(s.z_m, -0.03, 1e-6);
  EXPECT_GT(s.sigma_speed_m_s, 0.0);
}

TEST(Locator, DeadSensorIsRejectedAndTheRestLocates) {
  const auto sensors = ring_sensors(6, 0.15);
  auto arr = exact_arrivals(sensors, 0.01, 0.02);
  arr[2].arrival_s.reset();
  arr[2].quality = 0.0;
  arr[4].quality = 0.0;  // quality 0 with a time: dead as well
  arr.pop_back();        // no row at all for s5
  const Summary s = locate(sensors, arr, fixed_speed());
  EXPECT_EQ(s.sensors_used.size(), 3u);
  EXPECT_TRUE(contains(s.sensors_rejected, "s2"));
  EXPECT_TRUE(contains(s.sensors_rejected, "s4"));
  EXPECT_TRUE(contains(s.sensors_rejected, "s5"));
  EXPECT_NEAR(s.y_m, 0.01, 1e-6);
  EXPECT_NEAR(s.z_m, 0.02, 1e-6);
}

TEST(Locator, GrosslyWrongArrivalIsRejected) {
  const auto sensors = ring_sensors(7, 0.15);
  std::mt19937_64 rng(7);
  auto arr = noisy_arrivals(sensors, 0.03, 0.05, 0.1e-6, rng);
  *arr[3].arrival_s += 8e-6;  // the picker locked onto a later mode
  Options opt = fixed_speed();
  const Summary s = locate(sensors, arr, opt);
  ASSERT_EQ(s.sensors_rejected.size(), 1u);
  EXPECT_EQ(s.sensors_rejected[0], "s3");
  EXPECT_LT(std::hypot(s.y_m - 0.03, s.z_m - 0.05), 1.5e-3);
  // Without screening the fit is worse (the robust loss alone limits the damage).
  opt.screening.reject_outliers = false;
  const Summary raw = locate(sensors, arr, opt);
  EXPECT_TRUE(raw.sensors_rejected.empty());
  EXPECT_GT(raw.rms_residual_s, 3 * s.rms_residual_s);
}

TEST(Locator, NoRejectionOnCleanNoisyData) {
  const auto sensors = ring_sensors(8, 0.15);
  std::mt19937_64 rng(11);
  int rejected = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Options opt = fixed_speed();
    opt.uncertainty.sigma_full_quality_s = 0.2e-6;
    opt.pixel_m = 2e-3;
    const Summary s = locate(sensors, noisy_arrivals(sensors, 0.02, -0.01, 0.2e-6, rng), opt);
    rejected += static_cast<int>(s.sensors_rejected.size());
  }
  EXPECT_EQ(rejected, 0);  // 5 sigma: false alarms at ~1e-6 per sensor
}

TEST(Locator, FewerThanThreeUsableIsAClearInputError) {
  const auto sensors = paper_sensors();
  auto arr = exact_arrivals(sensors, 0.0, 0.05);
  arr[0].quality = 0.0;
  arr[1].arrival_s.reset();
  arr[1].quality = 0.0;
  try {
    locate(sensors, arr, fixed_speed());
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("only 2 usable"), std::string::npos) << m;
    EXPECT_NE(m.find("P1"), std::string::npos) << m;
  }
  // With --speed auto (4 unknowns), 3 live sensors are not enough.
  auto three = exact_arrivals(sensors, 0.0, 0.05);
  three[3].quality = 0.0;
  EXPECT_THROW(locate(sensors, three, Options{}), InputError);
}

TEST(Locator, ExactlyThreeSensorsWarnsAndListsBothSolutions) {
  // Three sensors and a source where the two hyperbolae cross twice.
  const std::vector<Sensor> sensors = {{"a", 0.0, 0.0}, {"b", 0.1, 0.0}, {"c", 0.05, 0.02}};
  const double y = 0.05, z = 0.3;
  const Summary s = locate(sensors, exact_arrivals(sensors, y, z), [] {
    Options o = fixed_speed();
    o.region = Region{-0.3, 0.4, -0.3, 0.5};
    return o;
  }());
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings[0].find("ambiguous"), std::string::npos);
  ASSERT_GE(s.candidates.size(), 2u);
  bool found_truth = false;
  for (const auto& c : s.candidates) {
    EXPECT_LT(c.rms_residual_s, 1e-10);
    found_truth |= std::hypot(c.y_m - y, c.z_m - z) < 1e-6;
  }
  EXPECT_TRUE(found_truth);
  const auto j = to_json(s);
  EXPECT_TRUE(j.contains("candidates"));
}

TEST(Locator, CoincidentSensorsAreAnInputError) {
  std::vector<Sensor> sensors = paper_sensors();
  sensors.push_back({"P5", 0.0, 0.150});
  Options opt = fixed_speed();
  opt.sensors_where = "layout.csv";
  try {
    locate(sensors, exact_arrivals(sensors, 0.0, 0.05), opt);
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("layout.csv: ", 0), 0u) << m;
    EXPECT_NE(m.find("coincide"), std::string::npos) << m;
  }
}

TEST(Locator, BadSpeedsAreInputErrors) {
  const auto sensors = paper_sensors();
  const auto arr = exact_arrivals(sensors, 0.0, 0.05);
  for (double v : {0.0, -5300.0, 1e9, double(NAN), double(INFINITY)}) {
    Options opt;
    opt.speed_m_s = v;
    try {
      locate(sensors, arr, opt);
      FAIL() << v;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--speed: ", 0), 0u) << e.what();
    }
  }
}

TEST(Locator, NonFiniteInputsAreInputErrors) {
  auto sensors = paper_sensors();
  auto arr = exact_arrivals(sensors, 0.0, 0.05);
  arr[1].arrival_s = NAN;
  EXPECT_THROW(locate(sensors, arr, fixed_speed()), InputError);
  arr = exact_arrivals(sensors, 0.0, 0.05);
  arr[1].quality = 1.5;
  EXPECT_THROW(locate(sensors, arr, fixed_speed()), InputError);
  arr = exact_arrivals(sensors, 0.0, 0.05);
  arr[1].id = "nobody";
  EXPECT_THROW(locate(sensors, arr, fixed_speed()), InputError);
  sensors[2].y_m = NAN;
  EXPECT_THROW(locate(sensors, exact_arrivals(paper_sensors(), 0.0, 0.05), fixed_speed()),
               InputError);
}

TEST(Locator, CollinearSensorsStayStable) {
  const std::vector<Sensor> sensors = {
      {"a", -0.1, 0.0}, {"b", -0.03, 0.0}, {"c", 0.04, 0.0}, {"d", 0.1, 0.0}};
  // Off the line: two mirror solutions, both exact; the one found is reported,
  // the mirror image in z is equally good.
  const Summary s = locate(sensors, exact_arrivals(sensors, 0.02, 0.05), fixed_speed());
  EXPECT_NEAR(s.y_m, 0.02, 1e-6);
  EXPECT_NEAR(std::abs(s.z_m), 0.05, 1e-6);
  EXPECT_TRUE(std::isfinite(s.sigma_y_m));
  // Never silently one side: both images are candidates, a warning names the
  // line, and sigma_z spans the two (the side is unknown).
  ASSERT_EQ(s.candidates.size(), 2u);
  EXPECT_NEAR(s.candidates[0].z_m, -s.candidates[1].z_m, 1e-6);
  EXPECT_TRUE(std::any_of(s.warnings.begin(), s.warnings.end(), [](const std::string& w) {
    return w.find("nearly on one line") != std::string::npos;
  }));
  EXPECT_GE(s.sigma_z_m, 0.05);
  // On the line: the normal direction is undetermined to first order.
  const Summary on = locate(sensors, exact_arrivals(sensors, 0.01, 0.0), fixed_speed());
  EXPECT_NEAR(on.y_m, 0.01, 1e-5);
  EXPECT_LT(std::abs(on.z_m), 2e-3);
  EXPECT_TRUE(std::isfinite(on.y_m) && std::isfinite(on.z_m));
  const auto j = to_json(on);  // must serialise whatever the covariance
  EXPECT_TRUE(j.contains("sigma_z_m"));
}

// Arrivals that do not fix the speed (all equal: the centre of a square, at
// any speed) leave the fitted speed wherever the search ended; it is reported
// as such.
TEST(Locator, ASpeedAtItsSearchBoundIsAWarning) {
  const std::vector<Sensor> square = {
      {"a", 0.0, 0.0}, {"b", 0.1, 0.0}, {"c", 0.0, 0.1}, {"d", 0.1, 0.1}, {"e", 0.05, 0.25}};
  std::vector<Arrival> equal;
  for (const auto& q : square) equal.push_back({q.id, 1e-5, 1.0});
  equal.pop_back();
  const std::vector<Sensor> four(square.begin(), square.end() - 1);
  const Summary s = locate(four, equal, Options{});
  EXPECT_TRUE(std::any_of(s.warnings.begin(), s.warnings.end(), [](const std::string& w) {
    return w.find("at the search bound") != std::string::npos;
  })) << s.speed_m_s;
  // A speed the arrivals do fix is not flagged.
  const Summary fixed = locate(square, exact_arrivals(square, 0.03, 0.04, 5600.0), Options{});
  EXPECT_FALSE(std::any_of(fixed.warnings.begin(), fixed.warnings.end(), [](const std::string& w) {
    return w.find("search bound") != std::string::npos;
  }));
}

TEST(Locator, SourceExactlyOnASensor) {
  const auto sensors = ring_sensors(6, 0.12);
  const Summary s =
      locate(sensors, exact_arrivals(sensors, sensors[1].y_m, sensors[1].z_m), fixed_speed());
  EXPECT_NEAR(s.y_m, sensors[1].y_m, 1e-6);
  EXPECT_NEAR(s.z_m, sensors[1].z_m, 1e-6);
  EXPECT_TRUE(std::isfinite(s.sigma_y_m));
  EXPECT_TRUE(s.sensors_rejected.empty());
}

TEST(Locator, SourceFarOutsideTheArray) {
  const auto sensors = ring_sensors(6, 0.1);
  // 0.9 m away, the default region ends at about 0.14 m.
  const Summary s = locate(sensors, exact_arrivals(sensors, 0.6, 0.7), fixed_speed());
  EXPECT_NEAR(s.y_m, 0.6, 1e-5);
  EXPECT_NEAR(s.z_m, 0.7, 1e-5);
  EXPECT_GT(s.sigma_y_m, 0.0);
}

TEST(Locator, NearFieldCorrectionRemovesTheBiasOfASensorInsideTheShockedArea) {
  const ShockSpeedProfile prof{{0.0, 0.002, 0.008}, {6600.0, 6000.0, 5300.0}};
  const TravelTimeModel m(prof);
  std::vector<Sensor> sensors = ring_sensors(6, 0.12);
  sensors.push_back({"near", 0.024, 0.013});
  const double y = 0.02, z = 0.015;  // 4.5 mm from "near"
  std::vector<Arrival> arr;
  for (const auto& s : sensors)
    arr.push_back({s.id, kT0 + m.time_s(std::hypot(y - s.y_m, z - s.z_m), 1.0 / kSpeed), 1.0});
  Options opt = fixed_speed();
  opt.screening.reject_outliers = false;
  const Summary plain = locate(sensors, arr, opt);
  opt.near_field = prof;
  const Summary corrected = locate(sensors, arr, opt);
  EXPECT_NEAR(corrected.y_m, y, 1e-6);
  EXPECT_NEAR(corrected.z_m, z, 1e-6);
  EXPECT_NEAR(corrected.t0_s, kT0, 1e-10);
  // Eq. 19 alone misplaces t0 by the shocked leg's lead of about 0.3 us.
  EXPECT_GT(std::abs(plain.t0_s - kT0), 1e-7);
  EXPECT_GT(plain.rms_residual_s, 1e3 * corrected.rms_residual_s);
  EXPECT_GT(std::hypot(plain.y_m - y, plain.z_m - z), 1e-5);
}

TEST(Locator, JsonHasTheContractKeys) {
  const auto sensors = paper_sensors();
  const auto j = to_json(locate(sensors, exact_arrivals(sensors, 0.02, 0.05), fixed_speed()));
  for (const char* k : {"y_m", "z_m", "sigma_y_m", "sigma_z_m", "speed_m_s", "rms_residual_s",
                        "sensors_used", "sensors_rejected", "image_peak"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["image_peak"].contains("y_m"));
  EXPECT_TRUE(j["image_peak"].contains("z_m"));
  EXPECT_TRUE(j["sensors_used"].is_array());
  EXPECT_DOUBLE_EQ(j["speed_m_s"].get<double>(), kSpeed);
}

}  // namespace
}  // namespace hvi::locate
