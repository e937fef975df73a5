#include "sim/output/plate.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/core.h>

#include "core/atomic_file.hpp"
#include "core/h5.hpp"
#include "sim/fe/solver.hpp"
#include "sim/output/xdmf.hpp"

namespace hvi::sim::output {

namespace {

constexpr const char* kMeshFile = "snapshots/plate_mesh.h5";
constexpr const char* kPlateCellFields[] = {"strain_yy", "strain_zz", "strain_yz", "von_mises_pa"};

std::string plate_file(std::size_t index) {
  return fmt::format("snapshots/plate_{:05d}.h5", index);
}

// float32 / int32 (XDMF Precision 4), shuffled and gzipped at level 1 (plate.hpp):
// the default run's plate series is 45 MB, not 168 MB, for ~0.1 s more a snapshot
// (measured in docs/simulate.md).
constexpr int kPrecision = 4;
constexpr Storage kStorage{.deflate_level = 1};

void write_plate_mesh(const std::filesystem::path& path, const fe::Grid& g, const PlateMesh& m) {
  io::write_h5_atomically(path, [&](H5::H5File& h5) {
    std::vector<float> xyz(3 * m.nodes());
    for (std::size_t n = 0; n < m.nodes(); ++n) {
      // Node index (i (ny+1) + j) (nz+1) + k back to (i, j, k).
      const auto q = static_cast<std::size_t>(m.grid_node[n]);
      const auto nz1 = static_cast<std::size_t>(g.nz + 1), ny1 = static_cast<std::size_t>(g.ny + 1);
      const auto p = g.position(static_cast<int>(q / nz1 / ny1), static_cast<int>(q / nz1 % ny1),
                                static_cast<int>(q % nz1));
      for (std::size_t d = 0; d < 3; ++d) xyz[3 * n + d] = static_cast<float>(p[d]);
    }
    put_f32(h5, "position_m", xyz, m.nodes(), 3, kStorage);
    put_i32(h5, "hexahedron", m.hexahedron, m.elements(), 8, kStorage);
    put_i32(h5, "grid_node", m.grid_node, m.nodes(), 1, kStorage);
    put_i32(h5, "grid_element", m.grid_element, m.elements(), 3, kStorage);
  });
}

void write_plate_fields(const std::filesystem::path& path, const fe::Solver& fe, const PlateMesh& m,
                        double time_s) {
  const fe::Grid& g = fe.grid();
  const std::array<const double*, 3> u = {fe.displacements(0).data(), fe.displacements(1).data(),
                                          fe.displacements(2).data()};
  const std::array<const double*, 3> v = {fe.velocities(0).data(), fe.velocities(1).data(),
                                          fe.velocities(2).data()};
  const std::size_t n = m.nodes(), e = m.elements();
  io::write_h5_atomically(path, [&](H5::H5File& h5) {
    std::vector<float> buf(3 * n);
    auto put_nodes = [&](const char* field, const std::array<const double*, 3>& src) {
      for (std::size_t q = 0; q < n; ++q)
        for (std::size_t d = 0; d < 3; ++d)
          buf[3 * q + d] = static_cast<float>(src[d][static_cast<std::size_t>(m.grid_node[q])]);
      put_f32(h5, field, buf, n, 3, kStorage);
    };
    put_nodes("displacement_m", u);
    put_nodes("velocity_m_s", v);
    std::vector<float> cell[4];
    for (auto& c : cell) c.resize(e);
    for (std::size_t c = 0; c < e; ++c) {
      const auto* ijk = &m.grid_element[3 * c];
      const auto eps = centroid_strain(g, u, ijk[0], ijk[1], ijk[2]);
      cell[0][c] = static_cast<float>(eps[1]);
      cell[1][c] = static_cast<float>(eps[2]);
      cell[2][c] = static_cast<float>(eps[3]);
      cell[3][c] = static_cast<float>(von_mises_pa(eps, fe.shear_modulus()));
    }
    for (std::size_t f = 0; f < 4; ++f) put_f32(h5, kPlateCellFields[f], cell[f], e, 1, kStorage);
    put_time_attribute(h5, time_s);
  });
}

std::string plate_grid(const std::string& file, double time_s, const PlateMesh& m) {
  const std::size_t n = m.nodes(), e = m.elements();
  std::string x = fmt::format(
      "   <Grid Name=\"t\" GridType=\"Uniform\">\n    <Time Value=\"{:.9g}\"/>\n"
      "    <Topology TopologyType=\"Hexahedron\" NumberOfElements=\"{}\" "
      "NodesPerElement=\"8\">\n     {}\n    </Topology>\n"
      "    <Geometry GeometryType=\"XYZ\">\n     {}\n    </Geometry>\n",
      time_s, e, xdmf_item(kMeshFile, "hexahedron", e, 8, true, kPrecision),
      xdmf_item(kMeshFile, "position_m", n, 3, false, kPrecision));
  x += xdmf_attribute(file, "displacement_m", "Node", n, 3, kPrecision);
  x += xdmf_attribute(file, "velocity_m_s", "Node", n, 3, kPrecision);
  for (const char* a : kPlateCellFields) x += xdmf_attribute(file, a, "Cell", e, 1, kPrecision);
  return x + "   </Grid>\n";
}

}  // namespace

PlateMesh plate_mesh(const fe::Grid& g) {
  // Indices are int32 (plate.hpp): the grid's node numbers must fit, which the
  // work bound (sim/work.hpp: 2e7 elements, ~2e7 nodes) keeps 100 times over.
  if (g.node_count() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::length_error(fmt::format(
        "plate snapshots: {} FE nodes do not fit the int32 connectivity", g.node_count()));
  PlateMesh m;
  std::vector<std::int32_t> index(g.node_count(), -1);
  for (int i = 0; i < g.nx; ++i)
    for (int j = 0; j < g.ny; ++j)
      for (int k = 0; k < g.nz; ++k) {
        if (g.has_hole() && g.in_hole(j, k)) continue;
        m.grid_element.insert(m.grid_element.end(), {i, j, k});
        for (const std::size_t q : g.hexahedron(i, j, k)) index[q] = 0;
      }
  // Mesh nodes in grid order, then the corners renumbered.
  for (std::size_t q = 0; q < index.size(); ++q)
    if (index[q] == 0) {
      index[q] = static_cast<std::int32_t>(m.grid_node.size());
      m.grid_node.push_back(static_cast<std::int32_t>(q));
    }
  m.hexahedron.reserve(8 * m.elements());
  for (std::size_t c = 0; c < m.elements(); ++c) {
    const auto* e = &m.grid_element[3 * c];
    for (const std::size_t q : g.hexahedron(e[0], e[1], e[2])) m.hexahedron.push_back(index[q]);
  }
  return m;
}

std::array<double, 6> centroid_strain(const fe::Grid& g, const std::array<const double*, 3>& u,
                                      int i, int j, int k) {
  // Trilinear brick: at the centroid du/dx_m is the mean of the 4 edge differences along m.
  double grad[3][3] = {};  // grad[d][m] = du_d / dx_m
  const double h[3] = {g.hx, g.hy, g.hz};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const std::size_t ex[2] = {g.node(i, j + a, k + b), g.node(i + 1, j + a, k + b)};
      const std::size_t ey[2] = {g.node(i + a, j, k + b), g.node(i + a, j + 1, k + b)};
      const std::size_t ez[2] = {g.node(i + a, j + b, k), g.node(i + a, j + b, k + 1)};
      const std::size_t* edges[3] = {ex, ey, ez};
      for (std::size_t d = 0; d < 3; ++d)
        for (std::size_t m = 0; m < 3; ++m)
          grad[d][m] += 0.25 * (u[d][edges[m][1]] - u[d][edges[m][0]]) / h[m];
    }
  return {grad[0][0],
          grad[1][1],
          grad[2][2],
          0.5 * (grad[1][2] + grad[2][1]),
          0.5 * (grad[0][2] + grad[2][0]),
          0.5 * (grad[0][1] + grad[1][0])};
}

double von_mises_pa(const std::array<double, 6>& eps, double shear_modulus_pa) {
  const double mean = (eps[0] + eps[1] + eps[2]) / 3.0;
  const double dxx = eps[0] - mean, dyy = eps[1] - mean, dzz = eps[2] - mean;
  const double ee = dxx * dxx + dyy * dyy + dzz * dzz +
                    2.0 * (eps[3] * eps[3] + eps[4] * eps[4] + eps[5] * eps[5]);
  return 2.0 * shear_modulus_pa * std::sqrt(1.5 * ee);
}

PlateSeries::PlateSeries(std::filesystem::path out_dir) : dir_(std::move(out_dir)) {
  io::ensure_directory(dir_ / "snapshots");
}

void PlateSeries::write(const fe::Solver& fe, double time_s) {
  if (times_.empty()) {  // the grid and its cut-out do not change
    mesh_ = plate_mesh(fe.grid());
    write_plate_mesh(dir_ / kMeshFile, fe.grid(), mesh_);
  }
  const std::string name = plate_file(times_.size());
  write_plate_fields(dir_ / name, fe, mesh_, time_s);
  times_.push_back(time_s);

  std::string grids;
  for (std::size_t s = 0; s < times_.size(); ++s)
    grids += plate_grid(plate_file(s), times_[s], mesh_);
  io::write_text(dir_ / "plate.xdmf", xdmf_temporal("plate", grids));
}

void PlateSeries::restore(const fe::Solver& fe, const std::vector<double>& times) {
  times_ = times;
  if (!times_.empty()) mesh_ = plate_mesh(fe.grid());
}

}  // namespace hvi::sim::output
