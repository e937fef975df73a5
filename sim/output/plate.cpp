#include "sim/output/plate.hpp"

#include <cmath>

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

void write_plate_mesh(const std::filesystem::path& path, const fe::Grid& g, const PlateMesh& m) {
  io::write_h5_atomically(path, [&](H5::H5File& h5) {
    std::vector<double> xyz(3 * m.nodes());
    for (std::size_t n = 0; n < m.nodes(); ++n) {
      // Node index (i (ny+1) + j) (nz+1) + k back to (i, j, k).
      const auto q = static_cast<std::size_t>(m.grid_node[n]);
      const auto nz1 = static_cast<std::size_t>(g.nz + 1), ny1 = static_cast<std::size_t>(g.ny + 1);
      const auto p = g.position(static_cast<int>(q / nz1 / ny1), static_cast<int>(q / nz1 % ny1),
                                static_cast<int>(q % nz1));
      for (std::size_t d = 0; d < 3; ++d) xyz[3 * n + d] = p[d];
    }
    put_f64(h5, "position_m", xyz, m.nodes(), 3);
    put_i64(h5, "hexahedron", m.hexahedron, m.elements(), 8);
    put_i64(h5, "grid_node", m.grid_node, m.nodes(), 1);
    put_i64(h5, "grid_element", m.grid_element, m.elements(), 3);
  });
}

std::string plate_grid(const std::string& file, double time_s, const PlateMesh& m) {
  const std::size_t n = m.nodes(), e = m.elements();
  std::string x = fmt::format(
      "   <Grid Name=\"t\" GridType=\"Uniform\">\n    <Time Value=\"{:.9g}\"/>\n"
      "    <Topology TopologyType=\"Hexahedron\" NumberOfElements=\"{}\" "
      "NodesPerElement=\"8\">\n     {}\n    </Topology>\n"
      "    <Geometry GeometryType=\"XYZ\">\n     {}\n    </Geometry>\n",
      time_s, e, xdmf_item(kMeshFile, "hexahedron", e, 8, true),
      xdmf_item(kMeshFile, "position_m", n, 3, false));
  x += xdmf_attribute(file, "displacement_m", "Node", n, 3);
  x += xdmf_attribute(file, "velocity_m_s", "Node", n, 3);
  for (const char* a : kPlateCellFields) x += xdmf_attribute(file, a, "Cell", e, 1);
  return x + "   </Grid>\n";
}

}  // namespace

PlateMesh plate_mesh(const fe::Grid& g) {
  PlateMesh m;
  std::vector<std::int64_t> index(g.node_count(), -1);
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
      index[q] = static_cast<std::int64_t>(m.grid_node.size());
      m.grid_node.push_back(static_cast<std::int64_t>(q));
    }
  m.hexahedron.reserve(8 * m.elements());
  for (std::size_t c = 0; c < m.elements(); ++c) {
    const auto* e = &m.grid_element[3 * c];
    for (const std::size_t q :
         g.hexahedron(static_cast<int>(e[0]), static_cast<int>(e[1]), static_cast<int>(e[2])))
      m.hexahedron.push_back(index[q]);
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
  const fe::Grid& g = fe.grid();
  if (times_.empty()) {  // the grid and its cut-out do not change
    mesh_ = plate_mesh(g);
    write_plate_mesh(dir_ / kMeshFile, g, mesh_);
  }
  const std::string name = plate_file(times_.size());
  const std::array<const double*, 3> u = {fe.displacements(0).data(), fe.displacements(1).data(),
                                          fe.displacements(2).data()};
  const std::array<const double*, 3> v = {fe.velocities(0).data(), fe.velocities(1).data(),
                                          fe.velocities(2).data()};
  const std::size_t n = mesh_.nodes(), e = mesh_.elements();
  io::write_h5_atomically(dir_ / name, [&](H5::H5File& h5) {
    std::vector<double> buf(3 * n);
    auto put_nodes = [&](const char* field, const std::array<const double*, 3>& src) {
      for (std::size_t q = 0; q < n; ++q)
        for (std::size_t d = 0; d < 3; ++d)
          buf[3 * q + d] = src[d][static_cast<std::size_t>(mesh_.grid_node[q])];
      put_f64(h5, field, buf, n, 3);
    };
    put_nodes("displacement_m", u);
    put_nodes("velocity_m_s", v);
    std::vector<double> cell[4];
    for (auto& c : cell) c.resize(e);
    for (std::size_t c = 0; c < e; ++c) {
      const auto* ijk = &mesh_.grid_element[3 * c];
      const auto eps = centroid_strain(g, u, static_cast<int>(ijk[0]), static_cast<int>(ijk[1]),
                                       static_cast<int>(ijk[2]));
      cell[0][c] = eps[1];
      cell[1][c] = eps[2];
      cell[2][c] = eps[3];
      cell[3][c] = von_mises_pa(eps, fe.shear_modulus());
    }
    for (std::size_t f = 0; f < 4; ++f) put_f64(h5, kPlateCellFields[f], cell[f], e, 1);
    put_time_attribute(h5, time_s);
  });
  times_.push_back(time_s);

  std::string grids;
  for (std::size_t s = 0; s < times_.size(); ++s)
    grids += plate_grid(plate_file(s), times_[s], mesh_);
  io::write_text(dir_ / "plate.xdmf", xdmf_temporal("plate", grids));
}

}  // namespace hvi::sim::output
