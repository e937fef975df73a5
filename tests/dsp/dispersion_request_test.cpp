// The dispersion request's checks (dsp/dispersion_request.hpp): one rule for
// `hvi dispersion` and hvi.dispersion(), each naming its own options. The
// command's exact messages are checked end to end in tests/e2e/bad_input_test.cpp
// and tests/python/test_dispersion.py.
#include "dsp/dispersion_request.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace hvi::dsp {
namespace {

const DispersionOptionNames kCli{"--material", "--cl",     "--ct",    "--thickness", "--fmin",
                                 "--fmax",     "--points", "--modes", "--force"};
const DispersionOptionNames kPy{"material", "cl_m_s", "ct_m_s", "thickness_m", "f_min_hz",
                                "f_max_hz", "points", "modes",  "force=True"};

DispersionRequest speeds(double cl, double ct, double d) {
  DispersionRequest r;
  r.cl_m_s = cl;
  r.ct_m_s = ct;
  r.thickness_m = d;
  return r;
}

std::string refusal(const DispersionRequest& r, const DispersionOptionNames& n) {
  try {
    checked_plate(r, n);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DispersionRequest, GivenSpeedsMakeThePlate) {
  const PlateElastic p = checked_plate(speeds(6531.0, 3205.0, 0.002), kCli);
  EXPECT_EQ(p.cl_m_s, 6531.0);
  EXPECT_EQ(p.ct_m_s, 3205.0);
  EXPECT_EQ(p.thickness_m, 0.002);
}

TEST(DispersionRequest, MessagesNameTheCallersOptions) {
  DispersionRequest r = speeds(6531.0, 3205.0, 2.0);
  EXPECT_EQ(refusal(r, kCli),
            "--thickness: a thin plate is at most 0.1 m thick, got 2 m (the value is in metres: "
            "0.002 for 2 mm)");
  EXPECT_EQ(refusal(r, kPy).rfind("thickness_m: a thin plate", 0), 0u);
  r = speeds(6531.0, 3205.0, 0.002);
  r.f_min_hz = 1e6;
  r.f_max_hz = 1e5;
  EXPECT_EQ(refusal(r, kCli), "--fmax: must exceed --fmin (1000000 Hz), got 100000");
  EXPECT_EQ(refusal(r, kPy), "f_max_hz: must exceed f_min_hz (1000000 Hz), got 100000");
  r = speeds(6531.0, 10.0, 0.002);
  EXPECT_EQ(refusal(r, kCli), "--ct: below --cl / 100 (a Poisson ratio above 0.49995): no solid");
  EXPECT_EQ(refusal(r, kPy),
            "ct_m_s: below cl_m_s / 100 (a Poisson ratio above 0.49995): no solid");
  r = speeds(6531.0, 6000.0, 0.002);
  EXPECT_EQ(refusal(r, kCli).rfind("--cl/--ct: longitudinal speed 6531 m/s must exceed", 0), 0u);
  r = DispersionRequest{};
  r.cl_m_s = 6531.0;
  r.thickness_m = 0.002;
  EXPECT_EQ(refusal(r, kCli), "--ct: required with --cl (shear speed in m/s)");
  r.cl_m_s.reset();
  EXPECT_EQ(refusal(r, kPy), "material: required (or give both cl_m_s and ct_m_s)");
}

TEST(DispersionRequest, WorkBoundsUnlessForced) {
  DispersionRequest r = speeds(6531.0, 3205.0, 0.002);
  r.points = kMaxDispersionPoints + 1;
  EXPECT_EQ(refusal(r, kCli),
            "--points: 200001 points would take minutes (about 4 s); at most 200000 without "
            "--force");
  EXPECT_NE(refusal(r, kPy).find("without force=True"), std::string::npos);
  r.force = true;
  EXPECT_EQ(refusal(r, kCli), "");
  r = speeds(6531.0, 3205.0, 0.002);
  r.f_max_hz = 1e12;
  EXPECT_EQ(refusal(r, kCli).rfind("--fmax: f_max x thickness = 2e+06 MHz mm", 0), 0u);
  r.force = true;
  EXPECT_EQ(refusal(r, kCli), "");
  // A soft shear speed reaches the mode bound at a lower f d.
  r = speeds(6531.0, 100.0, 0.002);
  EXPECT_EQ(refusal(r, kCli).rfind("--ct: f_max x thickness / cT = 40 shear", 0), 0u);
  // The degenerate low end is not lifted by force.
  r = speeds(6531.0, 3205.0, 1e-9);
  r.force = true;
  EXPECT_EQ(refusal(r, kCli).rfind("--fmin: f_min x thickness", 0), 0u);
}

TEST(DispersionRequest, UnknownModeIsNamedAsTheModesOption) {
  DispersionRequest r = speeds(6531.0, 3205.0, 0.002);
  r.points = 4;
  r.modes = {"S0", "X7"};
  try {
    dispersion_curves(r, kPy);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("modes: unknown mode 'X7'", 0), 0u);
  }
  r.modes = {"S0"};
  EXPECT_EQ(dispersion_curves(r, kCli).modes(), std::vector<std::string>{"S0"});
}

}  // namespace
}  // namespace hvi::dsp
