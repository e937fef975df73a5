#pragma once
// Surface strain gauges on the FE plate: which element faces hold a gauge, and
// the in-plane strain there.
//
// Why a gauge is a set of faces: the bilinear faces' strains jump across an
// element edge, and taking the +y/+z face alone would move an edge gauge by up
// to an element (0.18 us of S0 travel at 1 mm). So a gauge inside an element
// is one face; on an edge, the two on either side; at a node, the four around
// it (fewer where the cut-out or the plate's edge takes some), with equal
// weights summing to one. On a symmetry plane the faces include the mirror
// images.
//
// Contract.
// - Strain: the in-plane gradient of the bilinear face interpolation at (y, z);
//   eps_yz is the tensor component (half the engineering shear), so Eq. 15 reads
//   eps = eps_zz cos^2(th) + eps_yy sin^2(th) + 2 eps_yz sin cos (along_path).
// - A gauge on the mirrored side of a symmetry plane is sampled at its mirror
//   image with eps_yz negated (GaugeCell::sign_yz).
// - find_gauge_faces never throws: a gauge off the grid or in the cut-out is
//   reported as such (GaugeCoverage), not as an error.
#include <array>
#include <cstddef>
#include <vector>

#include "sim/fe/grid.hpp"

namespace hvi::sim::fe {

struct SurfaceStrain {
  double eps_yy = 0.0, eps_zz = 0.0, eps_yz = 0.0;
};

// Eq. 15: the strain along the in-plane direction from (y_i, z_i) to (y, z);
// theta is measured from the z axis. At the source itself, eps_zz.
double along_path(const SurfaceStrain& s, double y, double z, double y_i, double z_i);

// One element face holding a gauge.
struct GaugeCell {
  std::array<std::size_t, 4> nodes{};  // face nodes (j,k), (j,k+1), (j+1,k), (j+1,k+1)
  double eta = 0.0, zeta = 0.0;        // the gauge's local coordinates in [0, 1] along y, z
  double sign_yz = 1.0;                // -1 when sampled at a mirror image across one plane
  double weight = 0.0;                 // share in the gauge's reading
};

// A gauge: the element faces meeting at its point, each with the gauge's own
// local coordinates there.
struct GaugeHandle {
  std::vector<GaugeCell> cells;
};

// Whether the FE holds a gauge: covered, or why not.
enum class GaugeCoverage {
  covered,
  off_plate,   // none of its faces is on the FE grid
  in_cut_out,  // on the grid, but every face is in the cut-out (the SPH region)
};
struct GaugeLookup {
  GaugeCoverage coverage = GaugeCoverage::off_plate;
  GaugeHandle handle;  // empty unless covered
  bool covered() const { return coverage == GaugeCoverage::covered; }
};

// The symmetry planes of the modelled part: a point on their far side is read
// at its mirror image.
struct MirrorPlanes {
  bool y = false, z = false;
  double y_m = 0.0, z_m = 0.0;
};

// The faces of `face` meeting at (y, z) within a millionth of an element.
GaugeLookup find_gauge_faces(const Grid& g, const MirrorPlanes& mirrors, double y, double z,
                             Face face);

// The weighted mean strain over the gauge's faces, from the nodal displacements
// uy, uz (indexed by Grid::node).
SurfaceStrain gauge_strain(const Grid& g, const double* uy, const double* uz, const GaugeHandle& h);

}  // namespace hvi::sim::fe
