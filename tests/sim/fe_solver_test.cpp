// FE far field: plate waves (S0 speed), energy and momentum balance, symmetry
// planes against the full model, absorbing edges, gauges and the SPH hole.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/material.hpp"
#include "sim/fe/solver.hpp"
#include "sim/simulate.hpp"

namespace {

using hvi::sim::Scene;
using hvi::sim::fe::Face;
using hvi::sim::fe::Options;
using hvi::sim::fe::Solver;

Scene plate(double size_y, double size_z, double thickness, double h) {
  Scene s;
  s.target.material = hvi::load_material("al2024");
  s.target.size_y_m = size_y;
  s.target.size_z_m = size_z;
  s.target.thickness_m = thickness;
  s.resolution.fe_size_m = h;
  s.physics.near_field = hvi::sim::NearField::none;
  s.physics.far_field = hvi::sim::FarField::fe;
  s.physics.symmetry_y = false;
  s.physics.symmetry_z = false;
  s.time.end_s = 1e-4;
  return s;
}

// Position (along z) of the largest u_z on the top face line j = 0, z > zmin,
// refined by a parabola through the peak and its neighbours.
double peak_z(const Solver& s, double zmin) {
  const auto& g = s.grid();
  int best = -1;
  double bv = 0.0;
  for (int k = 1; k < g.nz; ++k) {
    const double z = g.z0 + k * g.hz;
    if (z < zmin) continue;
    const double v = s.displacement(g.node(0, 0, k))[2];
    if (v > bv) bv = v, best = k;
  }
  const double ym = s.displacement(g.node(0, 0, best - 1))[2];
  const double yp = s.displacement(g.node(0, 0, best + 1))[2];
  const double off = 0.5 * (ym - yp) / (ym - 2.0 * bv + yp);
  return g.z0 + (best + off) * g.hz;
}

// A long (sigma = 15 t) through-thickness-uniform in-plane pulse in a
// plane-strain strip: both halves travel at the S0 plate speed sqrt(E/(rho(1-nu^2))).
TEST(FeSolver, InPlanePulseTravelsAtThePlateSpeed) {
  const double t = 2e-3;
  Scene sc = plate(1e-3, 0.6, t, 1e-3);
  Options o;
  o.strip_y = true;
  Solver s(sc, o);
  const auto& m = sc.target.material;
  const double nu = m.poisson_ratio(), sigma = 15.0 * t, A = 1e-6;
  s.set_initial_state(
      [&](double x, double, double z) {
        const double gz = A * std::exp(-0.5 * z * z / (sigma * sigma));
        const double ezz = -z / (sigma * sigma) * gz;
        return std::array<double, 3>{-nu / (1.0 - nu) * ezz * x, 0.0, gz};
      },
      {});
  const double dt = s.stable_dt();
  double t1 = 0, z1 = 0;
  while (s.time() < 40e-6) {
    s.advance(dt);
    if (t1 == 0.0 && s.time() >= 12e-6) t1 = s.time(), z1 = peak_z(s, 0.02);
  }
  const double z2 = peak_z(s, 0.02), speed = (z2 - z1) / (s.time() - t1);
  std::printf("S0 pulse speed %.1f m/s (plate speed %.1f m/s)\n", speed, m.plate_speed_m_s());
  EXPECT_NEAR(speed, m.plate_speed_m_s(), 0.03 * m.plate_speed_m_s());
  EXPECT_NEAR(speed, m.plate_speed_m_s(), 0.005 * m.plate_speed_m_s());  // measured: 0.1 %
}

// Hann force pulse on a free plate: mechanical energy equals the work done
// (no damping), and the momentum equals the discrete impulse to round-off.
TEST(FeSolver, ConservesEnergyAndMomentum) {
  Scene sc = plate(40e-3, 40e-3, 2e-3, 1e-3);
  sc.force.enabled = true;
  sc.force.amplitude_n = 10.0;
  sc.force.duration_s = 2e-6;
  sc.impact.y_m = 1.3e-3;
  sc.impact.z_m = -2.7e-3;
  Solver s(sc);
  EXPECT_EQ(s.effects(), (std::vector<std::string>{"fe", "force_pulse"}));
  const double dt = s.stable_dt();
  auto F = [&](double tt) {
    if (tt <= 0 || tt >= 2e-6) return 0.0;
    const double v = std::sin(std::numbers::pi * tt / 2e-6);
    return 10.0 * v * v;
  };
  double impulse = 0.0, worst = 0.0;
  while (s.time() < 8e-6) {
    const double t0 = s.time();
    s.advance(dt);
    impulse += 0.5 * dt * (F(t0) + F(s.time()));
    const auto e = s.energy();
    if (s.time() > 2e-6)
      worst = std::max(worst, std::abs(e.total_j - e.external_work_j) / e.external_work_j);
  }
  double px = 0, py = 0, pz = 0;
  const auto& g = s.grid();
  for (std::size_t n = 0; n < g.node_count(); ++n) {
    const auto v = s.velocity(n);
    px += s.mass(n) * v[0];
    py += s.mass(n) * v[1];
    pz += s.mass(n) * v[2];
  }
  std::printf("energy balance error %.2e, momentum %.6e vs impulse %.6e N s\n", worst, px, impulse);
  EXPECT_LT(worst, 0.005);
  EXPECT_LT(s.energy_error(), 0.005);
  EXPECT_NEAR(px, impulse, 1e-12 * impulse);
  EXPECT_LT(std::abs(py) + std::abs(pz), 1e-12 * impulse);
}

// The energy balance holds at every step while a force acts, not only after:
// the work booked with the energy at t_n is the work up to t_n. An FE-only
// force-pulse scene through simulate() (as pencil-lead-break.toml) reports a
// small energy_error (it reported 1.0 when the work ran half a kick ahead of
// the energy).
TEST(FeSolver, ForcePulseEnergyBalanceClosesWhileTheForceActs) {
  for (const char* shape : {"step-release", "hann"}) {
    Scene sc = plate(40e-3, 40e-3, 2e-3, 1e-3);
    sc.force.enabled = true;
    sc.force.amplitude_n = 1.0;
    sc.force.shape = shape;
    sc.force.rise_s = 2e-6;
    sc.force.duration_s = 2.5e-6;
    sc.impact.y_m = 4.3e-3;
    sc.impact.z_m = -2.7e-3;
    sc.time.end_s = 6e-6;
    sc.sensors.push_back({"P1", 0.0, 0.012});
    Solver s(sc);
    const double dt = s.stable_dt();
    double worst = 0.0;
    while (s.time() < 4e-6) {
      s.advance(dt);
      worst = std::max(worst, s.energy_error());
    }
    hvi::sim::SimulateOptions o;
    o.progress = false;
    const auto r = hvi::sim::simulate(sc, o);
    std::printf("%s: worst per-step energy error %.2e, simulate energy_error %.2e\n", shape, worst,
                r.energy_error);
    EXPECT_LT(worst, 1e-9) << shape;  // constant dt: exact to round-off
    // simulate() shortens its last step to land on end_s; after a change of dt the
    // leapfrog energy at t_n (1/2 m v_{n-1/2}.v_{n+1/2}) is off by a transient
    // of a few 1e-3 (measured 2.8e-3, 1.2e-3) that is not a drift: it decays within
    // two equal steps. Before the fix this was 1.0.
    EXPECT_LT(r.energy_error, 5e-3) << shape;
    EXPECT_EQ(r.particles, 0u);
  }
}

// The step-release pulse of the scene contract: ramp over rise_s, linear
// release to zero at duration_s. Its impulse is A duration / 2.
TEST(FeSolver, StepReleasePulseRampsAndReleasesLinearly) {
  Scene sc = plate(20e-3, 20e-3, 2e-3, 1e-3);
  sc.force.enabled = true;
  sc.force.amplitude_n = 2.0;
  sc.force.shape = "step-release";
  sc.force.rise_s = 2e-6;
  sc.force.duration_s = 2.5e-6;
  Solver s(sc);
  const double dt = 1e-8;  // below the stable step
  ASSERT_LT(dt, s.stable_dt());
  while (s.time() < 3e-6) s.advance(dt);
  double px = 0.0;
  const auto& g = s.grid();
  for (std::size_t n = 0; n < g.node_count(); ++n) px += s.mass(n) * s.velocity(n)[0];
  // The kicks sample F at t_n = n dt: a trapezoid rule, exact for a piecewise linear F
  // whose kinks fall on the samples (2.0 and 2.5 us do).
  EXPECT_NEAR(px, 0.5 * 2.0 * 2.5e-6, 1e-9 * 2.5e-6);
  sc.force.rise_s = 3e-6;
  EXPECT_THROW(Solver{sc}, hvi::InputError);
}

// A half (quarter) model with symmetry planes gives the full model's strains
// at a gauge and at its mirror images.
TEST(FeSolver, SymmetryPlanesEqualTheMirroredFullModel) {
  Scene full = plate(30e-3, 30e-3, 2e-3, 1e-3);
  full.force.enabled = true;
  full.force.amplitude_n = 5.0;
  full.force.duration_s = 1.5e-6;
  Scene half = full, quarter = full;
  half.physics.symmetry_y = true;
  quarter.physics.symmetry_y = quarter.physics.symmetry_z = true;
  Solver sf(full), sh(half), sq(quarter);
  EXPECT_EQ(sh.grid().ny, 15);
  EXPECT_EQ(sq.grid().nz, 15);
  const double dt = std::min({sf.stable_dt(), sh.stable_dt(), sq.stable_dt()});
  const double gy = 4.3e-3, gz = 7.6e-3;
  double worst = 0.0, scale = 0.0;
  for (int step = 0; step < 120; ++step) {
    sf.advance(dt);
    sh.advance(dt);
    sq.advance(dt);
    for (Face f : {Face::top, Face::bottom})
      for (double sy : {1.0, -1.0})
        for (double sz : {1.0, -1.0}) {
          const auto a = sf.surface_strain(sy * gy, sz * gz, f);
          for (const Solver* s : {&sh, &sq}) {
            const auto b = s->surface_strain(sy * gy, sz * gz, f);
            worst = std::max({worst, std::abs(a.eps_yy - b.eps_yy), std::abs(a.eps_zz - b.eps_zz),
                              std::abs(a.eps_yz - b.eps_yz)});
          }
          scale = std::max({scale, std::abs(a.eps_yy), std::abs(a.eps_zz), std::abs(a.eps_yz)});
        }
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-9 * scale);
  // And the full model is itself mirror symmetric: eps_yz flips sign across y = 0.
  const auto p = sf.surface_strain(gy, gz, Face::top), m = sf.surface_strain(-gy, gz, Face::top);
  EXPECT_NEAR(p.eps_yz, -m.eps_yz, 1e-9 * scale);
  EXPECT_NEAR(p.eps_yy, m.eps_yy, 1e-9 * scale);
}

// The absorbing layer: an S0 pulse runs into the far edge of a strip; the
// reflection seen at a gauge is much smaller with the layer on.
double reflected_peak(bool absorbing) {
  Scene sc = plate(1e-3, 0.3, 2e-3, 1e-3);
  sc.physics.absorbing_edges = absorbing;
  Options o;
  o.strip_y = true;
  o.absorbing_width_m = 0.06;
  Solver s(sc, o);
  const double sigma = 5e-3, z0 = -0.05, A = 1e-6;
  const double c = sc.target.material.plate_speed_m_s();
  // A right-going wave: v = -c du/dz.
  s.set_initial_state(
      [&](double, double, double z) {
        return std::array<double, 3>{0.0, 0.0,
                                     A * std::exp(-0.5 * (z - z0) * (z - z0) / (sigma * sigma))};
      },
      [&](double, double, double z) {
        const double gz = A * std::exp(-0.5 * (z - z0) * (z - z0) / (sigma * sigma));
        return std::array<double, 3>{0.0, 0.0, c * (z - z0) / (sigma * sigma) * gz};
      });
  const auto gauge = s.locate_gauge(0.5e-3, 0.03, Face::top);
  // Direct pulse passes z = 0.03 at ~14 us; the edge reflection returns at ~ 40 us.
  double peak = 0.0;
  const double dt = s.stable_dt();
  while (s.time() < 70e-6) {
    s.advance(dt);
    if (s.time() > 25e-6) peak = std::max(peak, std::abs(s.strain(gauge).eps_zz));
  }
  return peak;
}

TEST(FeSolver, AbsorbingEdgesSuppressTheEdgeReflection) {
  const double bare = reflected_peak(false), damped = reflected_peak(true);
  std::printf("edge reflection peak strain: free edge %.3e, absorbing %.3e (factor %.0f)\n", bare,
              damped, bare / damped);
  EXPECT_GT(bare, 0.0);
  EXPECT_LT(damped, bare / 20.0);
}

TEST(FeSolver, StrainGaugesAndEq15) {
  // A uniform strain field is read back exactly on both faces, and Eq. 15 projects it.
  Scene sc = plate(10e-3, 12e-3, 2e-3, 1e-3);
  Solver s(sc);
  const double eyy = 1e-4, ezz = -2e-4, eyz = 3e-5;
  s.set_initial_state(
      [&](double, double y, double z) {
        return std::array<double, 3>{0.0, eyy * y + eyz * z, ezz * z + eyz * y};
      },
      {});
  for (Face f : {Face::top, Face::bottom}) {
    const auto e = s.surface_strain(1.234e-3, -3.21e-3, f);
    EXPECT_NEAR(e.eps_yy, eyy, 1e-12);
    EXPECT_NEAR(e.eps_zz, ezz, 1e-12);
    EXPECT_NEAR(e.eps_yz, eyz, 1e-12);
  }
  hvi::sim::fe::SurfaceStrain e{eyy, ezz, eyz};
  const double th = std::atan2(3.0, 4.0);  // from the z axis
  EXPECT_NEAR(hvi::sim::fe::along_path(e, 3.0, 4.0, 0.0, 0.0),
              ezz * std::cos(th) * std::cos(th) + eyy * std::sin(th) * std::sin(th) +
                  2 * eyz * std::sin(th) * std::cos(th),
              1e-15);
  EXPECT_NEAR(hvi::sim::fe::along_path(e, 0.0, 5.0, 0.0, 0.0), ezz, 1e-15);
  EXPECT_NEAR(hvi::sim::fe::along_path(e, 5.0, 0.0, 0.0, 0.0), eyy, 1e-15);
  EXPECT_THROW(s.surface_strain(20e-3, 0.0, Face::top), hvi::InputError);
}

// A gauge on an element edge (node) reads the mean of the two (four) elements
// meeting there, not the one on the +y/+z side: a displacement field with a
// kink along the edge gives each side its own uniform strain.
TEST(FeSolver, GaugeOnAnElementEdgeOrNodeAveragesTheElementsMeetingThere) {
  Scene sc = plate(10e-3, 12e-3, 2e-3, 1e-3);  // nodes on whole millimetres
  Solver s(sc);
  const double ye = 1e-3, ze = 2e-3;   // a node line along z and one along y
  const double a = 1e-4, b = -3e-4;    // eps_yy below / above ye
  const double c = 2e-4, d = 6e-4;     // eps_zz below / above ze
  const double q = 5e-5, r = -1.5e-4;  // du_z/dy below / above ye
  auto kink = [](double v, double v0, double below, double above) {
    return (v < v0 ? below : above) * (v - v0);
  };
  s.set_initial_state(
      [&](double, double y, double z) {
        return std::array<double, 3>{0.0, kink(y, ye, a, b), kink(z, ze, c, d) + kink(y, ye, q, r)};
      },
      {});
  for (Face f : {Face::top, Face::bottom}) {
    // Inside an element: that element's own strain.
    const auto in = s.surface_strain(ye + 0.3e-3, ze - 0.6e-3, f);
    EXPECT_EQ(s.locate_gauge(ye + 0.3e-3, ze - 0.6e-3, f).cells.size(), 1u);
    EXPECT_NEAR(in.eps_yy, b, 1e-12);
    EXPECT_NEAR(in.eps_zz, c, 1e-12);
    EXPECT_NEAR(in.eps_yz, 0.5 * r, 1e-12);
    // On the edge y = ye: the mean of the elements on either side of it.
    const auto edge = s.locate_gauge(ye, ze + 0.4e-3, f);
    EXPECT_EQ(edge.cells.size(), 2u);
    const auto e = s.strain(edge);
    EXPECT_NEAR(e.eps_yy, 0.5 * (a + b), 1e-12);
    EXPECT_NEAR(e.eps_zz, d, 1e-12);
    EXPECT_NEAR(e.eps_yz, 0.25 * (q + r), 1e-12);
    // On the node (ye, ze): the mean of the four elements around it.
    const auto node = s.locate_gauge(ye, ze, f);
    EXPECT_EQ(node.cells.size(), 4u);
    const auto n = s.strain(node);
    EXPECT_NEAR(n.eps_yy, 0.5 * (a + b), 1e-12);
    EXPECT_NEAR(n.eps_zz, 0.5 * (c + d), 1e-12);
    EXPECT_NEAR(n.eps_yz, 0.25 * (q + r), 1e-12);
  }
  // On the plate's outer edge only the element inside it holds the gauge.
  const auto rim = s.locate_gauge(s.grid().y0, ze + 0.4e-3, Face::top);
  EXPECT_EQ(rim.cells.size(), 1u);
}

// On a symmetry plane the gauge's faces include their mirror images, so the
// shear strain normal to the plane, odd about it, reads zero.
TEST(FeSolver, GaugeOnASymmetryPlaneReadsNoShearAcrossIt) {
  Scene sc = plate(10e-3, 12e-3, 2e-3, 1e-3);
  sc.physics.symmetry_y = true;
  Solver s(sc);
  s.set_initial_state(
      [&](double, double y, double z) {
        return std::array<double, 3>{0.0, 1e-4 * y, -2e-4 * z + 3e-5 * y};
      },
      {});
  const auto on = s.locate_gauge(0.0, 0.4e-3, Face::top);
  EXPECT_EQ(on.cells.size(), 2u);
  const auto e = s.strain(on), off = s.surface_strain(0.3e-3, 0.4e-3, Face::top);
  EXPECT_NEAR(off.eps_yz, 1.5e-5, 1e-12);
  EXPECT_NEAR(e.eps_yz, 0.0, 1e-12);
  EXPECT_NEAR(e.eps_yy, 1e-4, 1e-12);
  EXPECT_NEAR(e.eps_zz, -2e-4, 1e-12);
}

TEST(FeSolver, CutsTheSphRegionOutAndListsTheTieNodes) {
  Scene sc = plate(20e-3, 30e-3, 2e-3, 1e-3);
  sc.physics.near_field = hvi::sim::NearField::sph;
  sc.physics.symmetry_y = true;
  sc.resolution.sph_region_y_m = 8e-3;  // half model: 4 mm of it
  sc.resolution.sph_region_z_m = 6e-3;
  Solver s(sc);
  const auto& g = s.grid();
  EXPECT_EQ(g.hole_j0, 0);
  EXPECT_EQ(g.hole_j1, 4);
  EXPECT_EQ(g.hole_k0, 12);
  EXPECT_EQ(g.hole_k1, 18);
  EXPECT_EQ(s.elements(), static_cast<std::size_t>(4 * (10 * 30 - 4 * 6)));
  // Boundary node columns: the face k = 12 and k = 18 (j = 0..4) and j = 4 (k = 12..18).
  EXPECT_EQ(s.tie_nodes().size(), static_cast<std::size_t>(5 * (5 + 5 + 7 - 2)));
  for (std::size_t n : s.tie_nodes()) EXPECT_GT(s.mass(n), 0.0);
  EXPECT_EQ(s.mass(g.node(2, 1, 14)), 0.0);  // inside the hole
  EXPECT_THROW(s.surface_strain(1e-3, 0.0, Face::top), hvi::InputError);
  {
    Options o;
    o.hole_inset_m = 1e-3;  // the tie's overlap band; the symmetry-plane edge stays
    Solver inset(sc, o);
    EXPECT_EQ(inset.grid().hole_j0, 0);
    EXPECT_EQ(inset.grid().hole_j1, 3);
    EXPECT_EQ(inset.grid().hole_k0, 13);
    EXPECT_EQ(inset.grid().hole_k1, 17);
    // A region across the plate's whole width: its z edges are the plate's
    // edges, not tied, so the inset leaves them open (no FE strip over the SPH).
    Scene wide = sc;
    wide.resolution.sph_region_z_m = 30e-3;
    Solver w(wide, o);
    EXPECT_EQ(w.grid().hole_k0, 0);
    EXPECT_EQ(w.grid().hole_k1, 30);
    EXPECT_EQ(w.grid().hole_j1, 3);
  }
  // Runs stably with the hole.
  s.set_initial_state({}, [&](double, double y, double z) {
    return std::array<double, 3>{1e-3 * std::exp(-((y - 8e-3) * (y - 8e-3) + z * z) / 1e-5), 0, 0};
  });
  s.advance(s.stable_dt());
  const double e0 = s.energy().total_j;
  for (int i = 0; i < 300; ++i) s.advance(s.stable_dt());
  EXPECT_NEAR(s.energy().total_j, e0, 0.005 * e0);
}

// tie::hole_edges places each tied edge itself (fe::Options::hole_edges): the last element
// boundary before `at` seen from outside the region, never past `keep`; the band left
// uncovered between the edge and `at` gives its mass to the edge's nodes.
TEST(FeSolver, PlacesTheTiedEdgesAndGivesTheUncoveredBandsMassToTheEdge) {
  Scene sc = plate(20e-3, 30e-3, 2e-3, 1e-3);
  sc.physics.near_field = hvi::sim::NearField::sph;
  sc.physics.symmetry_y = true;
  sc.resolution.sph_region_y_m = 8e-3;  // y in [0, 4] mm
  sc.resolution.sph_region_z_m = 6e-3;  // z in [-3, 3] mm
  Options o;
  o.hole_edges[1] = {2.6e-3, 3.4e-3};    // y high: boundary 3 mm, 0.4 mm uncovered
  o.hole_edges[2] = {-1.7e-3, -2.4e-3};  // z low: boundary -2 mm, 0.3 mm uncovered
  Solver s(sc, o);
  const auto& g = s.grid();
  EXPECT_EQ(g.hole_j0, 0);   // the symmetry plane's edge stays there
  EXPECT_EQ(g.hole_j1, 3);   // y = 3 mm
  EXPECT_EQ(g.hole_k0, 13);  // z = -2 mm
  EXPECT_EQ(g.hole_k1, 18);  // not given: the inset rule (0 here)
  const double rho = sc.target.material.density_kg_m3, t = 2e-3;
  const double plate = rho * t * 10e-3 * 30e-3, hole = rho * t * 3e-3 * 5e-3;
  const double band = rho * t * (0.4e-3 * 5e-3 + 0.3e-3 * 3e-3);
  double total = 0.0;
  for (int i = 0; i <= g.nx; ++i)
    for (int j = 0; j <= g.ny; ++j)
      for (int k = 0; k <= g.nz; ++k) total += s.mass(g.node(i, j, k));
  EXPECT_NEAR(total, plate - hole + band, 1e-12 * plate);
  // No boundary between `at` and `keep`: the edge goes inside `at` (over free particles),
  // keeping `keep` on the FE side, and nothing is uncovered.
  Options over;
  over.hole_edges[1] = {2.3e-3, 2.5e-3};
  Solver s2(sc, over);
  EXPECT_EQ(s2.grid().hole_j1, 2);
  double total2 = 0.0;
  for (int i = 0; i <= g.nx; ++i)
    for (int j = 0; j <= g.ny; ++j)
      for (int k = 0; k <= g.nz; ++k) total2 += s2.mass(s2.grid().node(i, j, k));
  EXPECT_NEAR(total2, plate - rho * t * 2e-3 * 6e-3, 1e-12 * plate);
  // Runs stably with the added mass.
  s.set_initial_state({}, [&](double, double y, double z) {
    return std::array<double, 3>{1e-3 * std::exp(-((y - 6e-3) * (y - 6e-3) + z * z) / 1e-5), 0, 0};
  });
  s.advance(s.stable_dt());
  const double e0 = s.energy().total_j;
  for (int i = 0; i < 300; ++i) s.advance(s.stable_dt());
  EXPECT_NEAR(s.energy().total_j, e0, 0.005 * e0);
}

TEST(FeSolver, StableStepAndThicknessLayers) {
  Scene sc = plate(10e-3, 10e-3, 2e-3, 1.5e-3);
  Solver s(sc);
  EXPECT_EQ(s.grid().nx, 4);  // at least 4 through the thickness: bricks, not cubes
  EXPECT_NEAR(s.grid().hx, 0.5e-3, 1e-15);
  EXPECT_NEAR(s.grid().hy, 10e-3 / 7, 1e-15);
  // The exact brick limit sits below Eq. 14's min(h)/cL, above h/(cL sqrt 3).
  const double cl = sc.target.material.longitudinal_speed_m_s();
  EXPECT_LT(s.stable_dt(), s.eq14_dt());
  EXPECT_GT(s.stable_dt() / 0.9, 0.5e-3 / (cl * std::sqrt(3.0)));
}

}  // namespace
