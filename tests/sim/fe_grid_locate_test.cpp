// sim/fe/grid_locate.hpp: the element holding a point and its local coordinates
// (inside, on a node, on an element edge, on the plate's edge, just beyond it
// within the tolerance (clamped), and off the grid), and fe::Solver::find_gauge's
// covered / not-covered answer without exceptions.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/material.hpp"
#include "sim/fe/grid_locate.hpp"
#include "sim/fe/solver.hpp"
#include "sim/simulate.hpp"

namespace {

using hvi::sim::fe::GaugeCoverage;
using hvi::sim::fe::Grid;
using hvi::sim::fe::locate_in_grid;
using hvi::sim::fe::locate_on_axis;

// 4 x 5 x 6 elements of 0.5 x 1 x 2 mm from (-1, -2.5, -6) mm.
Grid grid() {
  Grid g;
  g.nx = 4;
  g.ny = 5;
  g.nz = 6;
  g.hx = 0.5e-3;
  g.hy = 1e-3;
  g.hz = 2e-3;
  g.x0 = -1e-3;
  g.y0 = -2.5e-3;
  g.z0 = -6e-3;
  return g;
}

TEST(FeGridLocate, AxisInsideAnElement) {
  const auto c = locate_on_axis(2.25, 5);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->index, 2);
  EXPECT_DOUBLE_EQ(c->local, 0.25);
}

TEST(FeGridLocate, AxisOnANodeBelongsToThePlusSideExceptTheLast) {
  const auto first = locate_on_axis(0.0, 5);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->index, 0);
  EXPECT_EQ(first->local, 0.0);
  const auto mid = locate_on_axis(3.0, 5);
  ASSERT_TRUE(mid);
  EXPECT_EQ(mid->index, 3);
  EXPECT_EQ(mid->local, 0.0);
  const auto last = locate_on_axis(5.0, 5);  // the far edge: the last element's high node
  ASSERT_TRUE(last);
  EXPECT_EQ(last->index, 4);
  EXPECT_EQ(last->local, 1.0);
}

TEST(FeGridLocate, AxisWithinTheToleranceOutsideIsClamped) {
  const auto lo = locate_on_axis(-0.5e-9, 5);
  ASSERT_TRUE(lo);
  EXPECT_EQ(lo->index, 0);
  EXPECT_EQ(lo->local, 0.0);
  const auto hi = locate_on_axis(5.0 + 0.5e-9, 5);
  ASSERT_TRUE(hi);
  EXPECT_EQ(hi->index, 4);
  EXPECT_EQ(hi->local, 1.0);
}

TEST(FeGridLocate, AxisBeyondTheToleranceIsOffTheGrid) {
  EXPECT_FALSE(locate_on_axis(-2e-9, 5));
  EXPECT_FALSE(locate_on_axis(5.0 + 2e-9, 5));
  EXPECT_FALSE(locate_on_axis(-1.0, 5));
  EXPECT_FALSE(locate_on_axis(7.5, 5));
  EXPECT_FALSE(locate_on_axis(std::numeric_limits<double>::infinity(), 5));
}

TEST(FeGridLocate, LocalCoordinateInAnotherElementIsClamped) {
  EXPECT_EQ(hvi::sim::fe::local_coordinate(2.999999, 3), 0.0);
  EXPECT_EQ(hvi::sim::fe::local_coordinate(4.000001, 3), 1.0);
  EXPECT_DOUBLE_EQ(hvi::sim::fe::local_coordinate(3.5, 3), 0.5);
}

TEST(FeGridLocate, PointInsideAnElement) {
  const Grid g = grid();
  // x: u = 2.5 -> (2, 0.5); y: u = 1.25 -> (1, 0.25); z: u = 4.75 -> (4, 0.75).
  const auto c = locate_in_grid(g, 0.25e-3, -1.25e-3, 3.5e-3);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->i, 2);
  EXPECT_EQ(c->j, 1);
  EXPECT_EQ(c->k, 4);
  EXPECT_NEAR(c->xi, 0.5, 1e-12);
  EXPECT_NEAR(c->eta, 0.25, 1e-12);
  EXPECT_NEAR(c->zeta, 0.75, 1e-12);
}

TEST(FeGridLocate, PointOnANode) {
  const Grid g = grid();
  const auto p = g.position(1, 3, 2);
  const auto c = locate_in_grid(g, p[0], p[1], p[2]);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->i, 1);
  EXPECT_EQ(c->j, 3);
  EXPECT_EQ(c->k, 2);
  EXPECT_NEAR(c->xi, 0.0, 1e-12);
  EXPECT_NEAR(c->eta, 0.0, 1e-12);
  EXPECT_NEAR(c->zeta, 0.0, 1e-12);
  // The grid's far corner: the last element, at its high node.
  const auto q = g.position(g.nx, g.ny, g.nz);
  const auto d = locate_in_grid(g, q[0], q[1], q[2]);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->i, g.nx - 1);
  EXPECT_EQ(d->j, g.ny - 1);
  EXPECT_EQ(d->k, g.nz - 1);
  EXPECT_NEAR(d->xi, 1.0, 1e-12);
  EXPECT_NEAR(d->eta, 1.0, 1e-12);
  EXPECT_NEAR(d->zeta, 1.0, 1e-12);
}

TEST(FeGridLocate, PointOnAnElementEdge) {
  const Grid g = grid();
  // On the edge x = x_2, y = y_4 (along z), a quarter into element k = 1.
  const auto p = g.position(2, 4, 1);
  const auto c = locate_in_grid(g, p[0], p[1], p[2] + 0.25 * g.hz);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->i, 2);
  EXPECT_EQ(c->j, 4);
  EXPECT_EQ(c->k, 1);
  EXPECT_NEAR(c->xi, 0.0, 1e-12);
  EXPECT_NEAR(c->eta, 0.0, 1e-12);
  EXPECT_NEAR(c->zeta, 0.25, 1e-12);
  // The same point's local coordinates in the element on the other side.
  hvi::sim::fe::GridCell other{1, 3, 1, 0.0, 0.0, 0.0};
  hvi::sim::fe::set_local_coordinates(g, p[0], p[1], p[2] + 0.25 * g.hz, other);
  EXPECT_NEAR(other.xi, 1.0, 1e-12);
  EXPECT_NEAR(other.eta, 1.0, 1e-12);
  EXPECT_NEAR(other.zeta, 0.25, 1e-12);
}

TEST(FeGridLocate, PointOutsideIsClampedWithinTheToleranceAndRefusedBeyond) {
  const Grid g = grid();
  const double x_top = g.x0, y_mid = 0.1e-3, z_mid = 0.3e-3;
  // A rounding error beyond the top face (1e-10 of an element): on the grid, clamped.
  const auto c = locate_in_grid(g, x_top - 1e-10 * g.hx, y_mid, z_mid);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->i, 0);
  EXPECT_EQ(c->xi, 0.0);
  const double y_end = g.y0 + g.ny * g.hy;
  const auto e = locate_in_grid(g, 0.0, y_end + 1e-10 * g.hy, z_mid);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->j, g.ny - 1);
  EXPECT_EQ(e->eta, 1.0);
  // Beyond the tolerance along any one axis: off the grid.
  EXPECT_FALSE(locate_in_grid(g, x_top - 1e-6 * g.hx, y_mid, z_mid));
  EXPECT_FALSE(locate_in_grid(g, 0.0, y_end + 1e-6 * g.hy, z_mid));
  EXPECT_FALSE(locate_in_grid(g, 0.0, y_mid, g.z0 - 1e-3));
}

hvi::sim::Scene plate_with_hole() {
  hvi::sim::Scene s;
  s.target.material = hvi::load_material("al2024");
  s.target.size_y_m = 20e-3;
  s.target.size_z_m = 20e-3;
  s.target.thickness_m = 2e-3;
  s.resolution.fe_size_m = 1e-3;
  s.resolution.sph_region_y_m = 6e-3;
  s.resolution.sph_region_z_m = 6e-3;
  s.physics.near_field = hvi::sim::NearField::sph;
  s.physics.far_field = hvi::sim::FarField::fe;
  s.physics.symmetry_y = false;
  s.physics.symmetry_z = false;
  s.time.end_s = 1e-6;
  return s;
}

TEST(FeGridLocate, FindGaugeSaysWhetherItIsCoveredWithoutThrowing) {
  hvi::sim::fe::Options o;
  o.hole = true;
  const hvi::sim::fe::Solver s(plate_with_hole(), o);
  ASSERT_TRUE(s.grid().has_hole());
  using hvi::sim::fe::Face;

  const auto in = s.find_gauge(7.3e-3, -5.6e-3, Face::top);
  EXPECT_TRUE(in.covered());
  EXPECT_EQ(in.coverage, GaugeCoverage::covered);
  EXPECT_EQ(in.handle.cells.size(), 1u);
  const auto located = s.locate_gauge(7.3e-3, -5.6e-3, Face::top);
  ASSERT_EQ(located.cells.size(), 1u);
  EXPECT_EQ(located.cells[0].nodes, in.handle.cells[0].nodes);
  EXPECT_EQ(located.cells[0].eta, in.handle.cells[0].eta);
  EXPECT_EQ(located.cells[0].zeta, in.handle.cells[0].zeta);

  const auto off = s.find_gauge(30e-3, 0.0, Face::bottom);
  EXPECT_FALSE(off.covered());
  EXPECT_EQ(off.coverage, GaugeCoverage::off_plate);
  EXPECT_TRUE(off.handle.cells.empty());
  EXPECT_THROW(s.locate_gauge(30e-3, 0.0, Face::bottom), hvi::InputError);

  const auto hole = s.find_gauge(0.2e-3, 0.3e-3, Face::top);
  EXPECT_FALSE(hole.covered());
  EXPECT_EQ(hole.coverage, GaugeCoverage::in_cut_out);
  EXPECT_TRUE(hole.handle.cells.empty());
  EXPECT_THROW(s.locate_gauge(0.2e-3, 0.3e-3, Face::top), hvi::InputError);
}

}  // namespace
