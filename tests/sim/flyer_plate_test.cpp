// Flyer plate (data/scenes/flyer-plate.toml): a quasi-1D slab-on-slab impact in
// a laterally periodic column. The shocked state in the target must be the
// Hugoniot jump of the two materials, solved here by impedance matching
// (sim/hugoniot.hpp), not typed in: plateau pressure and shock speed within 3%,
// total energy drift under 1%.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <gtest/gtest.h>

#include "sim/hugoniot.hpp"
#include "sim/scene.hpp"
#include "sim/simulate.hpp"
#include "tests/sim/fit.hpp"

namespace {

using namespace hvi::sim;

struct FlyerResult {
  double plateau_pa = 0.0;
  double shock_speed_m_s = 0.0;
  double energy_error = 0.0;
  PlanarImpact jump;
};

const GaugeSummary& gauge(const SimulationSummary& s, const std::string& id) {
  for (const auto& g : s.gauges)
    if (g.id == id) return g;
  throw std::runtime_error("no gauge " + id);
}
const ProbeHistory& probe(const SimulationSummary& s, const std::string& id) {
  for (const auto& p : s.probes)
    if (p.id == id) return p;
  throw std::runtime_error("no probe " + id);
}

FlyerResult run_flyer(double velocity) {
  const auto path = std::filesystem::path(HVI_DATA_DIR) / "scenes" / "flyer-plate.toml";
  const auto base = load_scene(path, {"projectile.velocity_m_s=" + std::to_string(velocity)});
  // Run until the shock is 2.6 mm deep (past the deepest probe, 2 mm), after the
  // flyer crosses its one-spacing gap; the release from the flyer's back face
  // reaches the probes later than that at every speed tested.
  const auto jump0 = planar_impact(base.projectile.material, base.target.material, velocity);
  const double end =
      1.5 * base.resolution.sph_spacing_m / velocity + 2.6e-3 / jump0.target.shock_velocity_m_s;
  const auto scene = load_scene(path, {"projectile.velocity_m_s=" + std::to_string(velocity),
                                       "time.end_s=" + fmt::format("{:.9g}", end)});
  SimulateOptions o;
  o.progress = false;
  const auto s = simulate(scene, o);
  FlyerResult r;
  r.jump = planar_impact(scene.projectile.material, scene.target.material, velocity);
  r.energy_error = s.energy_error;
  // Shock speed: least-squares slope of depth against half-maximum arrival over
  // the probes past the first (the first sees the start-up of the contact).
  std::vector<std::pair<double, double>> pts;  // (arrival, x)
  for (const char* id : {"d1.0mm", "d1.5mm", "d2.0mm"}) {
    const auto& g = gauge(s, id);
    EXPECT_TRUE(g.covered) << id;
    EXPECT_TRUE(g.arrival_s.has_value()) << id;
    if (g.arrival_s) pts.emplace_back(*g.arrival_s, g.x_m);
  }
  r.shock_speed_m_s = hvi::sim::testing::least_squares_slope(pts);
  // Plateau: median pressure at 1 mm depth once the shock front (about 3h
  // wide) has passed, until the end of the run (before any release arrives).
  const auto& p = probe(s, "d1.0mm");
  const double t0 = *gauge(s, "d1.0mm").arrival_s + 0.08e-6;
  std::vector<double> plateau;
  for (std::size_t k = 0; k < s.time_s.size(); ++k)
    if (s.time_s[k] >= t0) plateau.push_back(p.pressure_pa[k]);
  EXPECT_GE(plateau.size(), 5u);
  std::nth_element(plateau.begin(), plateau.begin() + plateau.size() / 2, plateau.end());
  r.plateau_pa = plateau.empty() ? 0.0 : plateau[plateau.size() / 2];
  return r;
}

class FlyerPlate : public ::testing::TestWithParam<double> {};

TEST_P(FlyerPlate, ShockedStateMatchesTheHugoniot) {
  const double v = GetParam();
  const auto r = run_flyer(v);
  const double p_err = r.plateau_pa / r.jump.target.pressure_pa - 1.0;
  const double us_err = r.shock_speed_m_s / r.jump.target.shock_velocity_m_s - 1.0;
  RecordProperty("pressure_error", std::to_string(p_err));
  RecordProperty("shock_speed_error", std::to_string(us_err));
  std::printf(
      "flyer %g m/s: plateau %.3f GPa (Hugoniot %.3f, %+.2f%%), Us %.0f m/s (Hugoniot %.0f, "
      "%+.2f%%), energy drift %.2e\n",
      v, r.plateau_pa * 1e-9, r.jump.target.pressure_pa * 1e-9, 100 * p_err, r.shock_speed_m_s,
      r.jump.target.shock_velocity_m_s, 100 * us_err, r.energy_error);
  EXPECT_LT(std::abs(p_err), 0.03);
  EXPECT_LT(std::abs(us_err), 0.03);
  EXPECT_LT(r.energy_error, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Speeds, FlyerPlate, ::testing::Values(1000.0, 2500.0, 4000.0));

}  // namespace
