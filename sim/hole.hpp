// The hole an impact leaves in the plate, measured from the final SPH particles
// (summary.json: hole_diameter_m, compared with Maiden's law).
#pragma once

#include "sim/scene.hpp"

namespace hvi::sim {

namespace sph {
class Solver;
}  // namespace sph

// Hole in the plate from the final SPH particles: cells of a (y, z) grid (two
// spacings wide) over the modelled plate holding under a quarter of their
// initial count of target particles still within the plate's thickness (one
// spacing of tolerance), connected to the impact point, unfolded over the
// symmetry planes; diameter of the disc of equal area (partly emptied cells
// around the hole count by the fraction missing). Reported in summary.json.
struct HoleEstimate {
  bool perforated = false;
  double area_m2 = 0.0;
  double diameter_m = 0.0;
};

HoleEstimate estimate_hole(const Scene& scene, const sph::Solver& sph);

// The through-opening, a second measure for the accuracy study
// (docs/sph-accuracy.md): the target particles still joined to the plate (the
// connected component, links shorter than link_spacings * dx, of the
// particle farthest from the impact point) are projected on the (y, z) plane
// (cells of one spacing); the opening is the empty region connected to the
// impact point, unfolded over the symmetry planes. Lips and petals bent out of
// the plane but attached count as plate wherever they are; detached debris
// does not. perforated is false when the impact point's cell is covered.
HoleEstimate estimate_through_opening(const Scene& scene, const sph::Solver& sph,
                                      double link_spacings = 1.6);

}  // namespace hvi::sim
