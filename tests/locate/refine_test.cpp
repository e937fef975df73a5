// Ceres refinement: analytic Jacobian against numeric differentiation, exact
// arrivals recovered to 1e-6 m, covariance against an independent (J^T J)^-1.
#include "locate/refine.hpp"

#include <gtest/gtest.h>

#include <ceres/numeric_diff_cost_function.h>
#include <Eigen/Dense>

#include "core/error.hpp"
#include "tests/locate/test_support.hpp"

namespace hvi::locate {
namespace {

using namespace testing;

// Ceres' central-difference Jacobian of the same residual (evaluated without
// derivatives) against the analytic one.
struct ResidualOnly {
  const ArrivalCost* cost;
  bool operator()(const double* pos, const double* c0, const double* q, double* r) const {
    const double* p[3] = {pos, c0, q};
    return cost->Evaluate(p, r, nullptr);
  }
};

void check_jacobian(const TravelTimeModel& model, double y, double z, double q) {
  const Observation o{"s", 0.05, -0.03, 40e-6, 0.2e-6};
  const ArrivalCost cost(o, kSpeed, &model);
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-6;
  ceres::NumericDiffCostFunction<ResidualOnly, ceres::CENTRAL, 1, 2, 1, 1> numeric(
      new ResidualOnly{&cost}, ceres::TAKE_OWNERSHIP, 1, nd);
  double pos[2] = {y, z}, c0 = kSpeed * 2e-6;
  const double* params[3] = {pos, &c0, &q};
  double ra = 0, rn = 0, ja0[2], ja1[1], ja2[1], jn0[2], jn1[1], jn2[1];
  double* ja[3] = {ja0, ja1, ja2};
  double* jn[3] = {jn0, jn1, jn2};
  ASSERT_TRUE(cost.Evaluate(params, &ra, ja));
  ASSERT_TRUE(numeric.Evaluate(params, &rn, jn));
  EXPECT_DOUBLE_EQ(ra, rn);
  const double a[4] = {ja0[0], ja0[1], ja1[0], ja2[0]};
  const double n[4] = {jn0[0], jn0[1], jn1[0], jn2[0]};
  // Central differences, step 1e-6 |x|: truncation and round-off both stay
  // below 1e-6 of the entry at >= 2 mm from the sensor.
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(a[k], n[k], 1e-6 * std::max(std::abs(n[k]), 1e-3))
        << "entry " << k << " at (" << y << ", " << z << ", q=" << q << ")";
}

TEST(ArrivalCost, AnalyticJacobianMatchesNumericEq19) {
  const TravelTimeModel m;
  check_jacobian(m, 0.01, 0.02, 1.0);
  check_jacobian(m, -0.2, 0.3, 1.3);
  check_jacobian(m, 0.0514, -0.0286, 0.8);  // 2 mm from the sensor
}

TEST(ArrivalCost, AnalyticJacobianMatchesNumericEq18) {
  const TravelTimeModel m(ShockSpeedProfile{{0.0, 0.002, 0.008}, {6600.0, 6000.0, 5300.0}});
  check_jacobian(m, 0.01, 0.02, 1.0);     // outside R
  check_jacobian(m, 0.053, -0.034, 1.1);  // 5 mm: inside the influenced area
}

TEST(ArrivalCost, FiniteOnTheSensor) {
  const TravelTimeModel m;
  const Observation o{"s", 0.05, -0.03, 40e-6, 0.2e-6};
  const ArrivalCost cost(o, kSpeed, &m);
  double pos[2] = {0.05, -0.03}, c0 = 0.1, q = 1.0, r = 0;
  double j0[2], j1[1], j2[1];
  const double* params[3] = {pos, &c0, &q};
  double* jac[3] = {j0, j1, j2};
  ASSERT_TRUE(cost.Evaluate(params, &r, jac));
  EXPECT_TRUE(std::isfinite(r));
  EXPECT_EQ(j0[0], 0.0);
  EXPECT_EQ(j0[1], 0.0);
}

struct ExactCase {
  const char* name;
  std::vector<Sensor> sensors;
  double y, z;
};

TEST(Refine, ExactArrivalsComeBackTo1e6m) {
  const std::vector<ExactCase> cases = {
      {"paper, inside", paper_sensors(), 0.021, 0.047},
      {"paper, outside the hull", paper_sensors(), 0.12, 0.14},
      {"ring 8", ring_sensors(8, 0.15), -0.04, 0.09},
      {"ring 5, far outside", ring_sensors(5, 0.1), 0.45, -0.3},
  };
  for (const auto& c : cases)
    for (bool auto_speed : {false, true}) {
      const auto obs = to_observations(c.sensors, exact_arrivals(c.sensors, c.y, c.z), 0.1e-6);
      if (auto_speed && obs.size() < 5) continue;  // 4 unknowns: exact fit, tested in locator
      RefineOptions ro;
      ro.speed_m_s = auto_speed ? 4800.0 : kSpeed;
      ro.estimate_speed = auto_speed;
      const RefineSummary s = refine(obs, {c.y + 0.01, c.z - 0.008}, ro);
      EXPECT_TRUE(s.converged) << c.name;
      EXPECT_NEAR(s.y_m, c.y, 1e-6) << c.name << " auto=" << auto_speed;
      EXPECT_NEAR(s.z_m, c.z, 1e-6) << c.name << " auto=" << auto_speed;
      EXPECT_NEAR(s.t0_s, kT0, 1e-10) << c.name;
      EXPECT_NEAR(s.speed_m_s, kSpeed, 1e-4) << c.name;
      EXPECT_LT(s.rms_residual_s, 1e-12) << c.name;
      EXPECT_TRUE(s.covariance_ok) << c.name;
    }
}

TEST(Refine, CovarianceEqualsInverseFisherInformation) {
  const auto sensors = ring_sensors(6, 0.12);
  const double y = 0.03, z = -0.02, sigma = 0.2e-6;
  const auto obs = to_observations(sensors, exact_arrivals(sensors, y, z), sigma);
  RefineOptions ro;
  ro.speed_m_s = kSpeed;
  ro.estimate_speed = true;
  const RefineSummary s = refine(obs, {0.0, 0.0}, ro);
  // Independent Jacobian of t_i = t0 + d_i / v in (y, z, t0, v), whitened.
  Eigen::MatrixXd j(6, 4);
  for (int i = 0; i < 6; ++i) {
    const double dy = y - obs[i].y_m, dz = z - obs[i].z_m, d = std::hypot(dy, dz);
    j.row(i) << dy / (d * kSpeed), dz / (d * kSpeed), 1.0, -d / (kSpeed * kSpeed);
  }
  j /= sigma;
  const Eigen::Matrix4d expected = (j.transpose() * j).inverse();
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      EXPECT_NEAR(s.covariance(a, b), expected(a, b),
                  1e-6 * std::sqrt(expected(a, a) * expected(b, b)))
          << a << "," << b;
}

TEST(Refine, TooFewObservationsIsAnInputError) {
  const auto sensors = ring_sensors(3, 0.1);
  const auto obs = to_observations(sensors, exact_arrivals(sensors, 0.0, 0.01), 1e-7);
  RefineOptions ro;
  ro.estimate_speed = true;
  EXPECT_THROW(refine(obs, {0.0, 0.0}, ro), InputError);
  ro.estimate_speed = false;
  EXPECT_NO_THROW(refine(obs, {0.0, 0.0}, ro));
}

}  // namespace
}  // namespace hvi::locate
