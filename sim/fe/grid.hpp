#pragma once
// The FE far field's mesh: one uniform grid of identical bricks.
//
// Why a structured grid: every element is the same brick, so its stiffness is
// computed once (sim/fe/element.hpp) and the hot loop needs no connectivity:
// a node's neighbours are index offsets, and a line of elements along z is unit
// stride in memory (the element kernel vectorises along it).
//
// Contract.
// - nx x ny x nz elements of hx x hy x hz; node (i, j, k) at
//   (x0 + i hx, y0 + j hy, z0 + k hz), index (i (ny+1) + j) (nz+1) + k.
// - x is the plate normal (i = 0 the impacted front face, Face::top); y, z in-plane.
// - The cut-out (the SPH near field's region, snapped to element boundaries) is
//   the element columns j in [hole_j0, hole_j1) x k in [hole_k0, hole_k1), all i;
//   empty when hole_j0 == hole_j1.
// Locating a point in the grid is sim/fe/grid_locate.hpp.
#include <array>
#include <cstddef>

namespace hvi::sim::fe {

enum class Face { top, bottom };  // top: front (impacted) face x = -t/2; bottom: x = +t/2

struct Grid {
  int nx = 0, ny = 0, nz = 0;
  double hx = 0, hy = 0, hz = 0;
  double x0 = 0, y0 = 0, z0 = 0;
  int hole_j0 = 0, hole_j1 = 0, hole_k0 = 0, hole_k1 = 0;

  std::size_t node(int i, int j, int k) const {
    return (static_cast<std::size_t>(i) * static_cast<std::size_t>(ny + 1) +
            static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(nz + 1) +
           static_cast<std::size_t>(k);
  }
  std::size_t node_count() const {
    return static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1) *
           static_cast<std::size_t>(nz + 1);
  }
  bool has_hole() const { return hole_j1 > hole_j0 && hole_k1 > hole_k0; }
  bool in_hole(int j, int k) const {  // element column (j, k)
    return j >= hole_j0 && j < hole_j1 && k >= hole_k0 && k < hole_k1;
  }
  std::array<double, 3> position(int i, int j, int k) const {
    return {x0 + i * hx, y0 + j * hy, z0 + k * hz};
  }
  // Element (i, j, k)'s corners in VTK/XDMF hexahedron order: the face at z_k
  // counter-clockwise seen from +z ((i,j), (i+1,j), (i+1,j+1), (i,j+1)), then the
  // same at z_k+1 (a positive Jacobian).
  std::array<std::size_t, 8> hexahedron(int i, int j, int k) const {
    return {
        node(i, j, k),     node(i + 1, j, k),     node(i + 1, j + 1, k),     node(i, j + 1, k),
        node(i, j, k + 1), node(i + 1, j, k + 1), node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
  }
};

}  // namespace hvi::sim::fe
