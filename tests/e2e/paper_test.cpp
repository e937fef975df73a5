// Checks against the paper on the hybrid SPH + FE model at the default
// scene's resolution (0.4 mm particles, 1 mm x 0.5 mm hex elements): Table 2
// (in process) and section 3.4 (through `hvi run` itself), and that an FE-only
// scene spends nothing in SPH code. The long ones (Figures 4-6, section 4's
// location on the bundled scenes, the accuracy/cost study) are in
// paper_heavy_test.cpp.
//
// To keep the default test run short the scenes are the default one cut
// down with --set: Table 2 on a 60 x 60 mm plate for 4 us (the shock passes
// 14 mm within 3 us); section 3.4 on an 80 x 80 mm plate with a 14 x 14 mm
// SPH spot for 8 us (the first edge reflection reaches the 30 mm gauges after
// the S0 onset). Those two runs are half models about y = 0 (the plane of
// incidence x-z is a mirror for the oblique impact; the normal one gives up
// its z = 0 mirror, so that 0 and 180 degrees are simulated independently,
// as in the paper's section 3.4).
//
// The paper's values at 0.2 mm particles (DESIGN.md): mu = 0.164 at 1.91 mm,
// shock speed 6600 m/s falling to the bulk speed by 8 mm; 0/180-degree
// arrival difference at 30 mm 0.09 us (normal) and 0.19 us (oblique). At
// 0.4 mm the near-spot peak is smeared over 2h ~ 1 mm, so the tests check the
// trends and physical bounds, not the 0.2 mm numbers (docs/run-accuracy.md
// has the measured ones).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/material.hpp"
#include "dsp/mode_split.hpp"
#include "sim/hugoniot.hpp"
#include "sim/scene.hpp"
#include "sim/simulate.hpp"
#include "tests/e2e/paper_support.hpp"

namespace fs = std::filesystem;

namespace {

using namespace hvi::paper_test;

// Section 3.4 and location: 30 mm at 0 and 180 degrees from the z axis, and
// five more sensors on a ring of 25-32 mm.
const char* kRingSensors =
    "sensors=[{id=\"A0deg\",y_m=0.0,z_m=0.03},{id=\"A180deg\",y_m=0.0,z_m=-0.03},"
    "{id=\"L1\",y_m=0.025,z_m=0.015},{id=\"L2\",y_m=-0.02,z_m=0.022},"
    "{id=\"L3\",y_m=-0.028,z_m=-0.008},{id=\"L4\",y_m=0.012,z_m=-0.027},"
    "{id=\"L5\",y_m=0.03,z_m=-0.01}]";
// Table 2's gauges 1-7 (mid-plane, along y).
const char* kProbes =
    "probes=[{id=\"g1\",x_m=0.0,y_m=0.00191,z_m=0.0},{id=\"g2\",x_m=0.0,y_m=0.00393,z_m=0.0},"
    "{id=\"g3\",x_m=0.0,y_m=0.00594,z_m=0.0},{id=\"g4\",x_m=0.0,y_m=0.00795,z_m=0.0},"
    "{id=\"g5\",x_m=0.0,y_m=0.00997,z_m=0.0},{id=\"g6\",x_m=0.0,y_m=0.012,z_m=0.0},"
    "{id=\"g7\",x_m=0.0,y_m=0.014,z_m=0.0}]";

std::vector<std::string> ring(std::vector<std::string> extra) {
  std::vector<std::string> v = {"target.size_y_m=0.08",
                                "target.size_z_m=0.08",
                                "resolution.sph_region_y_m=0.014",
                                "resolution.sph_region_z_m=0.014",
                                "time.gauge_rate_hz=50e6",
                                "time.snapshot_interval_s=0",
                                "time.end_s=8e-6",
                                "probes=[]",
                                kRingSensors};
  v.insert(v.end(), extra.begin(), extra.end());
  return v;
}

const HviRun& normal_run() {
  static const HviRun r =
      hvi_run("normal", scene_path("default"), ring({"physics.symmetry_z=false"}));
  return r;
}

const HviRun& oblique_run() {
  static const HviRun r =
      hvi_run("oblique", scene_path("default"),
              ring({"projectile.angle_deg=32", "projectile.velocity_m_s=4050"}));
  return r;
}

// Table 2 / Figure 3 on the hybrid run: the peak compression falls
// monotonically along y through the SPH spot (g1-g3) and through the FE plate
// beyond the tie (g5-g7), and what crosses the tie is below what left the
// spot; by Eq. 16 the shock speed is well above the bulk speed at 1.9 mm and
// the bulk speed by 8 mm. g4 (7.95 mm) lies in the band the FE drives (within
// 2h of the 16 mm spot's edge) and is sampled from the FE; it is printed, not
// ranked: the tied band does not transmit the front cleanly yet (docs/tie.md,
// "Not done"; docs/run-accuracy.md has the numbers).
TEST(Paper, Table2CompressionFallsAlongYThroughTheTie) {
  const auto scene = hvi::sim::load_scene(
      scene_path("default"), {"target.size_y_m=0.06", "target.size_z_m=0.06", "time.end_s=4e-6",
                              "time.snapshot_interval_s=0", "sensors=[]", kProbes});
  hvi::sim::SimulateOptions o;
  o.progress = false;
  const auto s = hvi::sim::simulate(scene, o);
  ASSERT_FALSE(s.interrupted);
  EXPECT_EQ(s.solvers, (std::vector<std::string>{"sph", "fe", "tie"}));
  const auto& m = scene.target.material;
  std::map<std::string, const hvi::sim::GaugeSummary*> g;
  for (const auto& x : s.gauges) {
    if (x.kind != "probe") continue;
    g[x.id] = &x;
    ASSERT_TRUE(x.covered) << x.id;
    std::printf("  %s y %.2f mm (%s): mu %.5f, Eq. 16 Us %.0f m/s, peak p %.3g GPa\n", x.id.c_str(),
                x.y_m * 1e3, x.source.c_str(), x.peak_compression,
                hvi::sim::shock_speed_from_compression(m, x.peak_compression),
                x.peak_pressure_pa * 1e-9);
    EXPECT_GT(x.peak_compression, 0.0) << x.id;
  }
  auto mu = [&](const char* id) { return g.at(id)->peak_compression; };
  for (const char* id : {"g1", "g2", "g3"}) EXPECT_EQ(g.at(id)->source, "sph") << id;
  for (const char* id : {"g4", "g5", "g6", "g7"}) EXPECT_EQ(g.at(id)->source, "fe") << id;
  EXPECT_GT(mu("g1"), mu("g2"));
  EXPECT_GT(mu("g2"), mu("g3"));
  EXPECT_GT(mu("g3"), mu("g5")) << "what crosses the tie is below what left the spot";
  EXPECT_GT(mu("g5"), mu("g6"));
  EXPECT_GT(mu("g6"), mu("g7"));
  // Upper bound: the planar impact's jump (mu 0.336, DESIGN.md) is the most a
  // sphere can compress the target; at 0.4 mm the peak is smeared over ~1 mm,
  // so it sits below the paper's 0.164 (0.2 mm), but it is still a strong shock.
  EXPECT_LT(mu("g1"), 0.336);
  EXPECT_GT(hvi::sim::shock_speed_from_compression(m, mu("g1")), 1.05 * m.bulk_sound_speed_m_s);
  for (const char* id : {"g4", "g5"})
    EXPECT_NEAR(hvi::sim::shock_speed_from_compression(m, mu(id)) / m.bulk_sound_speed_m_s, 1.0,
                0.01)
        << id << ": the bulk speed by 8 mm";
}

// Section 3.4: at 30 mm the 0/180-degree S0 arrival difference is small for
// the normal impact and larger for the oblique one (the projectile's
// tangential momentum along +z; paper 0.09 us and 0.19 us), and the oblique
// impact's downrange (0 degree) signal is the larger one (paper: the magnitude
// falls from 0 to 180 degrees). The onset is where |S0| first reaches 10% of
// its peak (interpolated; 50 MHz gauges): the AIC picker is unreliable on
// records this short.
TEST(Paper, Section34ObliqueImpactIsAnisotropicAt30mm) {
  const HviRun& n = normal_run();
  const HviRun& o = oblique_run();
  ASSERT_FALSE(n.summary.is_null());
  ASSERT_FALSE(o.summary.is_null());
  struct Side {
    double onset_s, peak;
  };
  auto side = [](const HviRun& r, const std::string& id) {
    for (const auto& p : hvi::dsp::split_modes(r.traces))
      if (p.id == id)
        return Side{onset_s(p.s0.samples, r.traces.t0_s, r.traces.dt_s, 0.1),
                    peak_abs(p.s0.samples)};
    ADD_FAILURE() << "no gauge " << id;
    return Side{NAN, NAN};
  };
  const Side n0 = side(n, "A0deg"), n180 = side(n, "A180deg");
  const Side o0 = side(o, "A0deg"), o180 = side(o, "A180deg");
  const double dn = n0.onset_s - n180.onset_s, d_o = o0.onset_s - o180.onset_s;
  std::printf(
      "30 mm, S0 onset 0/180 deg: normal %.3f / %.3f us (diff %.3f us, peak ratio %.3f), oblique "
      "%.3f / %.3f us (diff %.3f us, peak ratio %.3f)\n",
      n0.onset_s * 1e6, n180.onset_s * 1e6, dn * 1e6, n0.peak / n180.peak, o0.onset_s * 1e6,
      o180.onset_s * 1e6, d_o * 1e6, o0.peak / o180.peak);
  ASSERT_TRUE(std::isfinite(dn) && std::isfinite(d_o));
  const double c_plate = 5585.0, dx = 0.4e-3;
  // Normal: the model is mirror-symmetric in z (lattice, grid, gauges), so
  // the two sides agree within one gauge sample (the paper's 0.09 us is its
  // own lattice's asymmetry).
  EXPECT_LT(std::abs(dn), 0.02e-6);
  EXPECT_NEAR(n0.peak / n180.peak, 1.0, 0.02);
  // Oblique: the paper's 0.19 us within a factor 2 (here the 0.4 mm SPH and
  // 1 mm FE; 0.1 us is 0.56 mm of S0 travel), downrange later and larger.
  EXPECT_GT(std::abs(d_o), 0.19e-6 / 2.0);
  EXPECT_LT(std::abs(d_o), 0.19e-6 * 2.0);
  EXPECT_GT(std::abs(d_o), std::abs(dn) + 0.5 * dx / c_plate);
  EXPECT_GT(o0.peak / o180.peak, 1.2);
}

// `hvi run` locates with the first-arrival picks its analysis shows: arrivals.csv
// is analysis.json's pick of each gauge (S0 half, screened), in its order, and
// they are what picking the S0 halves of traces.csv again gives. summary.json
// carries location.json whole. Why: the run used to pick twice, and the two
// pickings could drift apart unseen.
TEST(Paper, RunLocatesWithTheAnalysisPicks) {
  const HviRun& r = normal_run();
  ASSERT_FALSE(r.summary.is_null());
  const auto& shown = r.analysis.at("traces");
  ASSERT_EQ(r.arrivals.size(), 7u);
  ASSERT_EQ(shown.size(), r.arrivals.size());
  hvi::dsp::PickOptions o;
  o.method = hvi::dsp::PickMethod::threshold_cfd;
  o.screen_s0 = true;
  const auto again = hvi::dsp::pick_arrivals(r.traces, o);
  ASSERT_EQ(again.size(), r.arrivals.size());
  for (std::size_t i = 0; i < r.arrivals.size(); ++i) {
    const auto& a = r.arrivals[i];
    EXPECT_EQ(a.id, shown[i].at("id").get<std::string>());
    EXPECT_EQ(a.id, again[i].id);
    ASSERT_TRUE(a.arrival_s && again[i].arrival_s) << a.id << ": every ring sensor is picked";
    const double t = shown[i].at("arrival_s").get<double>();
    EXPECT_NEAR(*a.arrival_s, t, 1e-9 * std::abs(t)) << a.id;  // arrivals.csv: 10 digits
    EXPECT_NEAR(a.quality, shown[i].at("pick_quality").get<double>(), 5e-5) << a.id;
    // traces.csv holds 10 digits of each sample: the picks agree to 1 % of a sample.
    EXPECT_NEAR(*again[i].arrival_s, t, 0.01 * r.traces.dt_s) << a.id;
  }
  nlohmann::json location = r.location;
  for (const char* stamp : {"hvi_version", "command_line"}) location.erase(stamp);
  EXPECT_EQ(r.summary.at("location"), location);
}

// An FE-only scene (the pencil-lead break) builds no SPH solver and spends no
// time in SPH code: summary.json's solvers, sph_steps and timing_s.sph.
TEST(Paper, FeOnlySceneSpendsNoTimeInSph) {
  const auto scene =
      hvi::sim::load_scene(fs::path(HVI_DATA_DIR) / "scenes" / "pencil-lead-break.toml",
                           {"target.size_y_m=0.12", "target.size_z_m=0.12", "time.end_s=4e-6",
                            "sensors=[{id=\"a\",y_m=0.0,z_m=0.0},{id=\"b\",y_m=-0.03,z_m=0.03}]"});
  const fs::path dir = fs::temp_directory_path() / ("hvi_paper_plb." + std::to_string(::getpid()));
  fs::remove_all(dir);
  hvi::sim::SimulateOptions o;
  o.progress = false;
  o.out_dir = dir;
  const auto s = hvi::sim::simulate(scene, o);
  std::ifstream js(dir / "summary.json");
  const auto j = nlohmann::json::parse(js);
  fs::remove_all(dir);
  EXPECT_EQ(s.solvers, std::vector<std::string>{"fe"});
  EXPECT_EQ(s.particles, 0u);
  EXPECT_EQ(s.sph_steps, 0u);
  ASSERT_TRUE(s.timing.sph.has_value());
  EXPECT_EQ(*s.timing.sph, 0.0);
  EXPECT_EQ(s.timing.coupled, 0.0);
  EXPECT_GT(s.fe_steps, 0u);
  EXPECT_EQ(s.fe_steps, s.steps);
  ASSERT_TRUE(s.timing.fe.has_value());
  EXPECT_GT(*s.timing.fe, 0.0);
  EXPECT_LE(*s.timing.fe, s.timing.total);
  // The same in the file other programs read.
  EXPECT_EQ(j.at("solvers"), nlohmann::json::array({"fe"}));
  EXPECT_EQ(j.at("sph_steps").get<std::size_t>(), 0u);
  EXPECT_EQ(j.at("timing_s").at("sph").get<double>(), 0.0);
  EXPECT_GT(j.at("timing_s").at("fe").get<double>(), 0.0);
  for (const char* key : {"setup", "coupled", "gauges", "output", "total", "step_control", "hole"})
    EXPECT_TRUE(j.at("timing_s").contains(key)) << key;
  EXPECT_EQ(std::count(s.effects.begin(), s.effects.end(), "sph"), 0);
}

}  // namespace
