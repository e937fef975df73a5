#pragma once
// Field snapshots of the FE plate (sim/fe) for ParaView, beside the particles'
// (snapshots.hpp): the active hex elements (the SPH cut-out left out) as one
// unstructured mesh written once, snapshots/plate_mesh.h5, one HDF5 file per
// snapshot, snapshots/plate_NNNNN.h5, and plate.xdmf, a temporal collection of
// Hexahedron grids rewritten atomically after each snapshot.
// Single precision for viewing (the exact gauge histories are in gauges.h5),
// chunked and gzip-compressed (byte shuffle, level 1; ParaView reads it as is);
// XDMF Precision="4". No dataset carries HDF5 time stamps (byte-reproducible).
// plate_mesh.h5: /position_m float32 [N,3] (undeformed node positions),
//   /hexahedron int32 [E,8] (mesh node indices, VTK order: fe::Grid::hexahedron),
//   /grid_node int32 [N] (fe::Grid::node index of each mesh node),
//   /grid_element int32 [E,3] (i, j, k of each element).
// plate_NNNNN.h5: float32 node fields /displacement_m, /velocity_m_s [N,3]
//   (v_{n+1/2}, half a step behind); float32 cell fields at each element's
//   centroid /strain_yy, /strain_zz, /strain_yz (in-plane small strain, tensor
//   shear), /von_mises_pa (2 G sqrt(3/2 e':e') of the centroid's deviatoric
//   strain e') [E]; attribute time_s (float64). Only the modelled part of a
//   symmetric scene is written.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hvi::sim::fe {
struct Grid;
class Solver;
}  // namespace hvi::sim::fe

namespace hvi::sim::output {

struct PlateMesh {
  std::vector<std::int32_t> grid_node;     // [N] grid node of each mesh node
  std::vector<std::int32_t> grid_element;  // [E,3] i, j, k
  std::vector<std::int32_t> hexahedron;    // [E,8] mesh node indices
  std::size_t nodes() const { return grid_node.size(); }
  std::size_t elements() const { return grid_element.size() / 3; }
};

// The elements outside the grid's cut-out and the nodes they use (in grid order).
// Throws std::length_error for a grid whose node numbers do not fit int32.
PlateMesh plate_mesh(const fe::Grid& g);

// Small strain (xx, yy, zz, yz, xz, xy; tensor shear) at the centroid of element
// (i, j, k) from the node displacements u[d][grid node].
std::array<double, 6> centroid_strain(const fe::Grid& g, const std::array<const double*, 3>& u,
                                      int i, int j, int k);
// Von Mises stress of an isotropic linear-elastic strain (shear modulus G).
double von_mises_pa(const std::array<double, 6>& eps, double shear_modulus_pa);

class PlateSeries {
 public:
  explicit PlateSeries(std::filesystem::path out_dir);
  // Writes one snapshot (and the mesh with the first) and updates plate.xdmf.
  void write(const fe::Solver& fe, double time_s);
  std::size_t count() const { return times_.size(); }
  // A restarted run: the snapshots (and the mesh) written before the checkpoint continue the
  // series.
  const std::vector<double>& times() const { return times_; }
  void restore(const fe::Solver& fe, const std::vector<double>& times);

 private:
  std::filesystem::path dir_;
  PlateMesh mesh_;
  std::vector<double> times_;
};

}  // namespace hvi::sim::output
