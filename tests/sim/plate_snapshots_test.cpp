// FE plate snapshots for ParaView (sim/output/plate.hpp): the mesh leaves the
// SPH cut-out out and orders corners as VTK does, the centroid strain is exact
// for a linear field, von Mises from strain, the files hold float32 / int32
// (shuffled, gzipped) equal to the solver's fields rounded once, and are
// byte-reproducible, and an FE-only run writes the plate series (and no
// particle series). ParaView itself reads them in tests/paraview/check_xdmf.py
// (ctest label paraview).
#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/material.hpp"
#include "sim/fe/solver.hpp"
#include "sim/output/plate.hpp"
#include "sim/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using hvi::sim::fe::Grid;
using hvi::sim::output::centroid_strain;
using hvi::sim::output::plate_mesh;
using hvi::sim::output::PlateSeries;
using hvi::sim::output::von_mises_pa;

Grid small_grid() {
  Grid g;
  g.nx = 2, g.ny = 4, g.nz = 3;
  g.hx = 0.5e-3, g.hy = 1e-3, g.hz = 2e-3;
  g.x0 = -0.5e-3, g.y0 = 0.0, g.z0 = -3e-3;
  g.hole_j0 = 1, g.hole_j1 = 3, g.hole_k0 = 1, g.hole_k1 = 2;  // 2 columns cut out
  return g;
}

TEST(PlateSnapshots, MeshLeavesTheCutOutOutAndOrdersCornersAsVtk) {
  const Grid g = small_grid();
  const auto m = plate_mesh(g);
  ASSERT_EQ(m.elements(), 2u * (4 * 3 - 2));
  // Every node of the 2 x 1 cut-out also belongs to an element around it.
  EXPECT_EQ(m.nodes(), g.node_count());
  std::set<std::array<std::int64_t, 3>> seen;
  for (std::size_t c = 0; c < m.elements(); ++c) {
    const std::array<std::int64_t, 3> ijk = {m.grid_element[3 * c], m.grid_element[3 * c + 1],
                                             m.grid_element[3 * c + 2]};
    EXPECT_FALSE(g.in_hole(static_cast<int>(ijk[1]), static_cast<int>(ijk[2])));
    seen.insert(ijk);
    // Corner q of the VTK hexahedron: (di, dj) = (0,0), (1,0), (1,1), (0,1), then dk = 1.
    const int di[8] = {0, 1, 1, 0, 0, 1, 1, 0}, dj[8] = {0, 0, 1, 1, 0, 0, 1, 1};
    for (int q = 0; q < 8; ++q) {
      const auto node = m.hexahedron[8 * c + static_cast<std::size_t>(q)];
      ASSERT_GE(node, 0);
      ASSERT_LT(static_cast<std::size_t>(node), m.nodes());
      EXPECT_EQ(static_cast<std::size_t>(m.grid_node[static_cast<std::size_t>(node)]),
                g.node(static_cast<int>(ijk[0]) + di[q], static_cast<int>(ijk[1]) + dj[q],
                       static_cast<int>(ijk[2]) + q / 4));
    }
  }
  EXPECT_EQ(seen.size(), m.elements());
}

TEST(PlateSnapshots, MeshDropsNodesOnlyTheCutOutUsed) {
  Grid g = small_grid();
  g.hole_j0 = 0, g.hole_j1 = 2, g.hole_k0 = 0, g.hole_k1 = 2;  // a corner cut-out 2 x 2
  const auto m = plate_mesh(g);
  EXPECT_EQ(m.elements(), 2u * (4 * 3 - 4));
  // The nodes (j, k) in {0, 1} x {0, 1} touch only cut-out elements: 4 per layer of 3.
  EXPECT_EQ(m.nodes(), g.node_count() - 4 * 3);
}

TEST(PlateSnapshots, NodeNumbersBeyondInt32AreRefused) {
  Grid g = small_grid();
  g.nx = g.ny = g.nz = 1300;  // 1301^3 = 2.2e9 nodes, refused before anything is allocated
  g.hole_j0 = g.hole_j1 = 0;
  EXPECT_THROW(plate_mesh(g), std::length_error);
}

TEST(PlateSnapshots, CentroidStrainIsExactForALinearField) {
  const Grid g = small_grid();
  const double a[3][3] = {{1e-4, 2e-4, -3e-4}, {4e-4, -5e-4, 6e-4}, {-7e-4, 8e-4, 9e-4}};
  std::vector<double> u[3];
  for (auto& c : u) c.resize(g.node_count());
  for (int i = 0; i <= g.nx; ++i)
    for (int j = 0; j <= g.ny; ++j)
      for (int k = 0; k <= g.nz; ++k) {
        const auto p = g.position(i, j, k);
        for (int d = 0; d < 3; ++d)
          u[d][g.node(i, j, k)] = a[d][0] * p[0] + a[d][1] * p[1] + a[d][2] * p[2];
      }
  const auto e = centroid_strain(g, {u[0].data(), u[1].data(), u[2].data()}, 1, 2, 0);
  const double expected[6] = {a[0][0],
                              a[1][1],
                              a[2][2],
                              0.5 * (a[1][2] + a[2][1]),
                              0.5 * (a[0][2] + a[2][0]),
                              0.5 * (a[0][1] + a[1][0])};
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(e[static_cast<std::size_t>(c)], expected[c], 1e-15);
}

TEST(PlateSnapshots, VonMisesFromStrain) {
  const double G = 27e9, nu = 0.33, E = 2.0 * G * (1.0 + nu), s = 100e6;
  EXPECT_NEAR(von_mises_pa({s / E, -nu * s / E, -nu * s / E, 0, 0, 0}, G), s, 1e-6 * s);
  EXPECT_NEAR(von_mises_pa({1e-3, 1e-3, 1e-3, 0, 0, 0}, G), 0.0, 1e-3);  // hydrostatic
  const double gamma = 1e-4;  // tensor shear: tau = 2 G eps_yz, von Mises sqrt(3) tau
  EXPECT_NEAR(von_mises_pa({0, 0, 0, gamma, 0, 0}, G), std::sqrt(3.0) * 2.0 * G * gamma, 1e-3);
}

hvi::sim::Scene fe_only_scene() {
  hvi::sim::Scene s;
  s.name = "plate-snapshots";
  s.target.material = hvi::load_material("al2024");
  s.target.size_y_m = s.target.size_z_m = 10e-3;
  s.target.thickness_m = 2e-3;
  s.resolution.fe_size_m = 1e-3;
  s.physics.near_field = hvi::sim::NearField::none;
  s.physics.far_field = hvi::sim::FarField::fe;
  s.physics.symmetry_y = s.physics.symmetry_z = false;
  s.force.enabled = true;
  s.force.amplitude_n = 1.0;
  s.force.duration_s = 1e-6;
  s.time.end_s = 2e-6;
  s.time.snapshot_interval_s = 1e-6;
  return s;
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

template <typename T>
std::vector<T> read_dataset(const H5::H5File& f, const char* name, const H5::DataType& file_type,
                            const H5::PredType& memory_type) {
  const H5::DataSet ds = f.openDataSet(name);
  EXPECT_TRUE(ds.getDataType() == file_type) << name;
  // Chunked, byte shuffle then gzip (plate.hpp).
  const H5::DSetCreatPropList p = ds.getCreatePlist();
  EXPECT_EQ(p.getLayout(), H5D_CHUNKED) << name;
  EXPECT_EQ(p.getNfilters(), 2) << name;
  EXPECT_TRUE(H5Pget_filter_by_id2(p.getId(), H5Z_FILTER_SHUFFLE, nullptr, nullptr, nullptr, 0,
                                   nullptr, nullptr) >= 0)
      << name;
  EXPECT_TRUE(H5Pget_filter_by_id2(p.getId(), H5Z_FILTER_DEFLATE, nullptr, nullptr, nullptr, 0,
                                   nullptr, nullptr) >= 0)
      << name;
  std::vector<T> v(static_cast<std::size_t>(ds.getSpace().getSimpleExtentNpoints()));
  ds.read(v.data(), memory_type);
  return v;
}

TEST(PlateSnapshots, SinglePrecisionCompressedAndByteReproducible) {
  const hvi::sim::Scene s = fe_only_scene();
  hvi::sim::fe::Solver fe(s);
  // A linear displacement (exact centroid strain) and a non-trivial velocity.
  const double a[3][3] = {{1e-4, 2e-4, -3e-4}, {4e-4, -5e-4, 6e-4}, {-7e-4, 8e-4, 9e-4}};
  fe.set_initial_state(
      [&](double x, double y, double z) {
        std::array<double, 3> u{};
        for (std::size_t d = 0; d < 3; ++d) u[d] = a[d][0] * x + a[d][1] * y + a[d][2] * z;
        return u;
      },
      [](double x, double y, double z) {
        return std::array<double, 3>{std::sin(1e3 * y), x * z * 1e6, 0.1};
      });
  const fs::path dir[2] = {fs::temp_directory_path() / "hvi_plate_f32_a",
                           fs::temp_directory_path() / "hvi_plate_f32_b"};
  for (const auto& d : dir) {
    fs::remove_all(d);
    PlateSeries series(d);
    series.write(fe, 0.0);
    series.write(fe, 1e-6);
  }
  for (const char* f : {"plate_mesh.h5", "plate_00000.h5", "plate_00001.h5"})
    EXPECT_EQ(file_bytes(dir[0] / "snapshots" / f), file_bytes(dir[1] / "snapshots" / f)) << f;
  const std::string x = file_bytes(dir[0] / "plate.xdmf");
  EXPECT_EQ(x.find("Precision=\"8\""), std::string::npos);
  EXPECT_NE(x.find("NumberType=\"Int\" Precision=\"4\""), std::string::npos);

  const Grid& g = fe.grid();
  const auto m = plate_mesh(g);
  {
    const H5::H5File mesh((dir[0] / "snapshots" / "plate_mesh.h5").string(), H5F_ACC_RDONLY);
    const auto hex = read_dataset<std::int32_t>(mesh, "hexahedron", H5::PredType::STD_I32LE,
                                                H5::PredType::NATIVE_INT32);
    EXPECT_EQ(hex, m.hexahedron);
    EXPECT_EQ(read_dataset<std::int32_t>(mesh, "grid_node", H5::PredType::STD_I32LE,
                                         H5::PredType::NATIVE_INT32),
              m.grid_node);
    EXPECT_EQ(read_dataset<std::int32_t>(mesh, "grid_element", H5::PredType::STD_I32LE,
                                         H5::PredType::NATIVE_INT32),
              m.grid_element);
    const auto xyz = read_dataset<float>(mesh, "position_m", H5::PredType::IEEE_F32LE,
                                         H5::PredType::NATIVE_FLOAT);
    ASSERT_EQ(xyz.size(), 3 * m.nodes());
    const auto q = static_cast<std::size_t>(m.grid_node.back());
    const auto p = g.position(g.nx, g.ny, g.nz);
    ASSERT_EQ(q, g.node(g.nx, g.ny, g.nz));
    for (std::size_t d = 0; d < 3; ++d)
      EXPECT_EQ(xyz[3 * (m.nodes() - 1) + d], static_cast<float>(p[d]));
  }
  const H5::H5File f((dir[0] / "snapshots" / "plate_00001.h5").string(), H5F_ACC_RDONLY);
  const auto u = read_dataset<float>(f, "displacement_m", H5::PredType::IEEE_F32LE,
                                     H5::PredType::NATIVE_FLOAT);
  const auto v =
      read_dataset<float>(f, "velocity_m_s", H5::PredType::IEEE_F32LE, H5::PredType::NATIVE_FLOAT);
  ASSERT_EQ(u.size(), 3 * m.nodes());
  ASSERT_EQ(v.size(), 3 * m.nodes());
  for (std::size_t n = 0; n < m.nodes(); ++n)
    for (int d = 0; d < 3; ++d) {
      const auto q = static_cast<std::size_t>(m.grid_node[n]);
      const auto c = 3 * n + static_cast<std::size_t>(d);
      ASSERT_EQ(u[c], static_cast<float>(fe.displacements(d)[q])) << n;
      ASSERT_EQ(v[c], static_cast<float>(fe.velocities(d)[q])) << n;
    }
  const auto zz =
      read_dataset<float>(f, "strain_zz", H5::PredType::IEEE_F32LE, H5::PredType::NATIVE_FLOAT);
  const auto vm =
      read_dataset<float>(f, "von_mises_pa", H5::PredType::IEEE_F32LE, H5::PredType::NATIVE_FLOAT);
  ASSERT_EQ(zz.size(), m.elements());
  ASSERT_EQ(vm.size(), m.elements());
  std::array<double, 6> exact{};
  exact[0] = a[0][0], exact[1] = a[1][1], exact[2] = a[2][2];
  exact[3] = 0.5 * (a[1][2] + a[2][1]), exact[4] = 0.5 * (a[0][2] + a[2][0]);
  exact[5] = 0.5 * (a[0][1] + a[1][0]);
  for (std::size_t c = 0; c < m.elements(); ++c) {
    EXPECT_NEAR(zz[c], a[2][2], 1e-6 * std::abs(a[2][2])) << c;  // float32: 6e-8 relative
    EXPECT_NEAR(vm[c], von_mises_pa(exact, fe.shear_modulus()),
                1e-6 * von_mises_pa(exact, fe.shear_modulus()))
        << c;
  }
  double time_s = 0.0;
  f.openGroup("/").openAttribute("time_s").read(H5::PredType::NATIVE_DOUBLE, &time_s);
  EXPECT_EQ(time_s, 1e-6);
  for (const auto& d : dir) fs::remove_all(d);
}

TEST(PlateSnapshots, FeOnlyRunWritesThePlateSeries) {
  const hvi::sim::Scene s = fe_only_scene();
  const fs::path dir = fs::temp_directory_path() / "hvi_plate_snapshots_test";
  fs::remove_all(dir);
  hvi::sim::SimulateOptions o;
  o.out_dir = dir;
  o.progress = false;
  const auto summary = hvi::sim::simulate(s, o);
  EXPECT_FALSE(fs::exists(dir / "particles.xdmf"));
  ASSERT_TRUE(fs::exists(dir / "plate.xdmf"));
  ASSERT_TRUE(fs::exists(dir / "snapshots" / "plate_mesh.h5"));
  ASSERT_TRUE(fs::exists(dir / "snapshots" / "plate_00002.h5"));
  EXPECT_FALSE(fs::exists(dir / "snapshots" / "plate_00003.h5"));
  std::ifstream in(dir / "plate.xdmf");
  std::stringstream text;
  text << in.rdbuf();
  const std::string x = text.str();
  EXPECT_NE(x.find("TopologyType=\"Hexahedron\" NumberOfElements=\"" +
                   std::to_string(summary.elements) + "\""),
            std::string::npos);
  EXPECT_NE(x.find("snapshots/plate_00002.h5:/von_mises_pa"), std::string::npos);
  H5::H5File mesh((dir / "snapshots" / "plate_mesh.h5").string(), H5F_ACC_RDONLY);
  hsize_t dims[2] = {};
  mesh.openDataSet("hexahedron").getSpace().getSimpleExtentDims(dims);
  EXPECT_EQ(dims[0], summary.elements);
  EXPECT_EQ(dims[1], 8u);
  fs::remove_all(dir);
}

}  // namespace
