// The long paper checks (ctest label "heavy"): the acceptance commands of
// issue 5 on the bundled scenes at their own resolution, and the accuracy/cost
// study of docs/run-accuracy.md (SPH spacing x FE size vs arrival-time error
// at 30 mm, location error, CPU and wall time).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/material.hpp"
#include "dsp/mode_split.hpp"
#include "dsp/spectrum.hpp"
#include "tests/e2e/paper_support.hpp"

namespace {

using namespace hvi::paper_test;

// Section 4 on the default scene (0.4 mm particles, 1 mm x 0.5 mm elements,
// 400 x 400 mm plate, the paper's four sensors of Figure 11): normal, and
// oblique at 32 degrees with the impact 30 mm off the centre line (full
// model). The paper: within 1 mm.
TEST(PaperHeavy, DefaultSceneNormalLocatedWithin1mm) {
  const HviRun r = hvi_run("heavy_normal", scene_path("default"), {});
  ASSERT_FALSE(r.summary.is_null());
  const double err = r.summary.at("error_m").get<double>();
  std::printf("default normal: error %.3f mm, cpu %.0f s, wall %.0f s\n", err * 1e3,
              r.summary.at("cpu_s").get<double>(), r.summary.at("wall_s").get<double>());
  EXPECT_LT(err, 1e-3);
  // The noise-free traces are timed at the front, not its numerical precursor:
  // the fitted source time is the first contact within 0.3 us (issue 9).
  const double contact = r.summary.at("first_contact_s").get<double>();
  const double t0 = r.summary.at("location").at("t0_s").get<double>();
  std::printf("default normal: source time %.3f us, first contact %.3f us\n", t0 * 1e6,
              contact * 1e6);
  EXPECT_NEAR(t0, contact, 0.3e-6);
}

TEST(PaperHeavy, DefaultSceneObliqueLocatedWithin1mm) {
  const HviRun r = hvi_run("heavy_oblique", scene_path("default"),
                           {"projectile.angle_deg=32", "impact.y_m=0.03"});
  ASSERT_FALSE(r.summary.is_null());
  const double err = r.summary.at("error_m").get<double>();
  std::printf("default oblique: error %.3f mm, cpu %.0f s, wall %.0f s\n", err * 1e3,
              r.summary.at("cpu_s").get<double>(), r.summary.at("wall_s").get<double>());
  EXPECT_LT(err, 1e-3);
}

// The pencil-lead break on its own scene: FE only (no SPH built, no SPH time),
// located within 3 mm (3 elements of its 1 mm grid; the force acts on one node).
TEST(PaperHeavy, PencilLeadBreakFeOnlyAndLocated) {
  const HviRun r = hvi_run("heavy_plb", scene_path("pencil-lead-break"), {});
  ASSERT_FALSE(r.summary.is_null());
  const auto& s = r.summary;
  EXPECT_EQ(s.at("solvers"), nlohmann::json::array({"fe"}));
  EXPECT_EQ(s.at("sph_steps").get<std::size_t>(), 0u);
  EXPECT_EQ(s.at("particles").get<std::size_t>(), 0u);
  EXPECT_EQ(s.at("timing_s").at("sph").get<double>(), 0.0);
  EXPECT_GT(s.at("timing_s").at("fe").get<double>(), 0.0);
  const double err = s.at("error_m").get<double>();
  std::printf("pencil-lead break: error %.3f mm, fe %.1f s of %.1f s cpu\n", err * 1e3,
              s.at("timing_s").at("fe").get<double>(), s.at("cpu_s").get<double>());
  EXPECT_LT(err, 3e-3);
}

// Figures 4-6 at (0, 42, 42) mm on the hybrid model at the default
// resolution (160 x 160 mm plate with absorbing edges, quarter model, 40 us so
// the A0 packet has passed): S0 = (top + bottom)/2 arrives first and is larger
// than A0 = (top - bottom)/2; most S0 energy lies below 1 MHz, most A0 energy
// below 200 kHz (paper: peak near 30 kHz in its 100 us record).
TEST(PaperHeavy, Figure4To6ModesAtTheGauge4242) {
  const HviRun r =
      hvi_run("fig4", scene_path("default"),
              {"target.size_y_m=0.16", "target.size_z_m=0.16", "physics.absorbing_edges=true",
               "time.snapshot_interval_s=0", "time.end_s=40e-6", "probes=[]",
               "sensors=[{id=\"F4\",y_m=0.042,z_m=0.042},{id=\"L1\",y_m=0.055,z_m=0.0},"
               "{id=\"L2\",y_m=-0.04,z_m=0.035},{id=\"L3\",y_m=-0.05,z_m=-0.015},"
               "{id=\"L4\",y_m=0.02,z_m=-0.052}]"});
  ASSERT_FALSE(r.summary.is_null());
  const auto pairs = hvi::dsp::split_modes(r.traces);
  const hvi::dsp::ModePair* p = nullptr;
  for (const auto& q : pairs)
    if (q.id == "F4") p = &q;
  ASSERT_NE(p, nullptr);
  const double dt = r.traces.dt_s, t0 = r.traces.t0_s;
  const double s0_on = onset_s(p->s0.samples, t0, dt, 0.1);
  const double a0_on = onset_s(p->a0.samples, t0, dt, 0.1);
  const double s0_peak = peak_abs(p->s0.samples), a0_peak = peak_abs(p->a0.samples);
  hvi::dsp::SpectrumOptions so;
  so.window = hvi::dsp::Window::rectangular;  // Parseval-exact energy fractions
  so.zero_pad_to = 4 * p->s0.samples.size();
  const auto s0_spec = hvi::dsp::spectrum(p->s0.samples, dt, so);
  const auto a0_spec = hvi::dsp::spectrum(p->a0.samples, dt, so);
  const double s0_below_1m = hvi::dsp::energy_fraction_below(s0_spec, 1e6);
  const double a0_below_200k = hvi::dsp::energy_fraction_below(a0_spec, 200e3);
  const auto m = hvi::load_material("al2024");
  const double r_m = std::hypot(0.042, 0.042);
  std::printf(
      "F4 (r %.1f mm): S0 onset %.2f us (r/cL %.2f, r/c_plate %.2f us), A0 onset %.2f us; peaks "
      "S0 %.3g, A0 %.3g; S0 energy < 1 MHz %.3f, A0 energy < 200 kHz %.3f, A0 peak %.0f kHz, S0 "
      "peak %.0f kHz; location error %.3f mm\n",
      r_m * 1e3, s0_on * 1e6, r_m / m.longitudinal_speed_m_s() * 1e6,
      r_m / m.plate_speed_m_s() * 1e6, a0_on * 1e6, s0_peak, a0_peak, s0_below_1m, a0_below_200k,
      hvi::dsp::peak_frequency_hz(a0_spec, 1e3) * 1e-3,
      hvi::dsp::peak_frequency_hz(s0_spec, 1e3) * 1e-3,
      r.summary.at("error_m").get<double>() * 1e3);
  EXPECT_LT(s0_on, a0_on) << "S0 leads";
  EXPECT_GT(s0_peak, a0_peak) << "S0 is larger";
  EXPECT_GT(s0_below_1m, 0.5) << "S0 energy mostly below 1 MHz";
  EXPECT_GT(a0_below_200k, 0.5) << "A0 energy mostly below 200 kHz";
  // The first arrival cannot beat the bulk longitudinal speed and is not later
  // than the low-frequency plate speed (the near-spot shock runs faster).
  EXPECT_GT(s0_on, r_m / m.longitudinal_speed_m_s());
  EXPECT_LT(s0_on, r_m / m.plate_speed_m_s());
}

// Accuracy/cost: the default scene's physics on a 160 x 160 mm plate with
// absorbing edges (quarter model, sensors within 60 mm, 16 us), at SPH spacing
// x FE in-plane size; the reference is the finest setting (0.2 mm x 0.5 mm).
// Measures the S0 onset at 30 mm (0 degrees; first 10% of the S0 peak,
// interpolated, 50 MHz gauges), the location error of `hvi run`, CPU and wall.
// Checks: every setting has the 30 mm onset within 0.15 us of the reference
// (the coarsest kernel support at the longitudinal speed) and locates within
// 2.5 mm.
TEST(PaperHeavy, AccuracyCostStudy) {
  struct Setting {
    double sph_mm, fe_mm;
  };
  const std::vector<Setting> settings = {
      {0.2, 0.5}, {0.4, 1.0}, {0.4, 0.5}, {0.3, 1.0}, {0.3, 0.5}};
  const std::vector<std::string> common = {
      "target.size_y_m=0.16",
      "target.size_z_m=0.16",
      "physics.absorbing_edges=true",
      "time.gauge_rate_hz=50e6",
      "time.snapshot_interval_s=0",
      "time.end_s=16e-6",
      "probes=[]",
      "sensors=[{id=\"A0deg\",y_m=0.0,z_m=0.03},{id=\"F4\",y_m=0.042,z_m=0.042},"
      "{id=\"L1\",y_m=0.055,z_m=0.0},{id=\"L2\",y_m=-0.04,z_m=0.035},"
      "{id=\"L3\",y_m=-0.05,z_m=-0.015},{id=\"L4\",y_m=0.02,z_m=-0.052},"
      "{id=\"L5\",y_m=0.045,z_m=-0.03}]"};
  double t_ref = NAN;
  std::printf(
      "| SPH spacing | FE size | particles | elements | steps | t(30 mm) | error vs ref | "
      "location error | CPU | wall |\n| --- | --- | --- | --- | --- | --- | --- | --- | "
      "--- | --- |\n");
  for (const auto& st : settings) {
    std::vector<std::string> sets = common;
    sets.push_back("resolution.sph_spacing_m=" + std::to_string(st.sph_mm * 1e-3));
    sets.push_back("resolution.fe_size_m=" + std::to_string(st.fe_mm * 1e-3));
    const std::string name = "study_" +
                             std::to_string(static_cast<int>(std::lround(st.sph_mm * 100))) + "_" +
                             std::to_string(static_cast<int>(std::lround(st.fe_mm * 100)));
    const HviRun r = hvi_run(name, scene_path("default"), sets);
    ASSERT_FALSE(r.summary.is_null()) << name;
    double t30 = NAN;
    for (const auto& p : hvi::dsp::split_modes(r.traces))
      if (p.id == "A0deg") t30 = onset_s(p.s0.samples, r.traces.t0_s, r.traces.dt_s, 0.1);
    if (std::isnan(t_ref)) t_ref = t30;
    const double err = r.summary.at("error_m").get<double>();
    std::printf(
        "| %.1f mm | %.1f mm | %zu | %zu | %zu | %.3f us | %+.3f us | %.3f mm | %.0f s | "
        "%.0f s |\n",
        st.sph_mm, st.fe_mm, r.summary.at("particles").get<std::size_t>(),
        r.summary.at("elements").get<std::size_t>(), r.summary.at("steps").get<std::size_t>(),
        t30 * 1e6, (t30 - t_ref) * 1e6, err * 1e3, r.summary.at("cpu_s").get<double>(),
        r.summary.at("wall_s").get<double>());
    std::fflush(stdout);
    // The onset is the front of a pulse whose rise near the spot is smeared
    // over the kernel support 2h of the coarsest lattice (2 x 1.3 x 0.4 mm):
    // 2h / cL = 0.16 us. Measured: 0.08-0.11 us early against the reference.
    EXPECT_NEAR(t30, t_ref, 0.15e-6) << name;
    // The compact scene's 16 us records leave the AIC picker little quiet
    // lead-in, so the location here is looser than section 4's (1 mm on the
    // full default scene, above): within 2.5 mm, measured 0.7-1.5 mm.
    EXPECT_LT(err, 2.5e-3) << name;
  }
}

}  // namespace
