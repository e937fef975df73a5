#pragma once
// Far field of the hybrid model (paper section 2.2): the plate outside the SPH
// near field as explicit 8-node linear hexahedra ("bricks") on one uniform grid.
//
// Why a structured grid: every element is the same brick, so its stiffness is
// computed once and the hot loop needs no connectivity. The brick's stiffness
// commutes with its three mirror reflections; in the basis of Walsh modes
// (products of +-1 node signs: mean, 3 gradients, 3 bilinear and 1 trilinear
// hourglass patterns, per displacement component) it is block diagonal with
// eight 3x3 blocks. The element force is: 3 butterflies of 8 nodal values ->
// eight 3x3 products -> 3 inverse butterflies (about 220 flops), vectorised
// along z.
//
// Maths contract.
// - Coordinates (DESIGN.md): x is the plate normal, the plate spans
//   x in [-t/2, t/2] (x = -t/2 is the impacted "top"/front face), y and z are
//   in-plane; the plate is centred at y = z = 0. A symmetry plane y = impact.y_m
//   (z = impact.z_m) makes the grid start at the plane with the normal
//   displacement of its nodes fixed to zero.
// - Linear elasticity, K = rho0 c0^2 and G0 of the material; small strain.
// - Integration (Options::integration):
//   incompatible_modes (default): Wilson-Taylor brick, u += sum_a (1 - xi_a^2)
//     alpha_a per component, the 9 internal modes condensed out once. Exact in
//     pure bending of a rectangular brick (no shear locking, no Poisson
//     stiffening through the thickness), passes the patch test, only the 6
//     rigid-body modes have zero energy: no hourglass control is needed.
//   selective_shear: every strain component is integrated exactly
//     (2x2x2 Gauss) except that each shear gradient du_d/dx_m (m != d) is taken
//     at the element's mid-plane along x_d: no shear locking, but linear
//     through-thickness Poisson stiffening (A0 +1.1 % with 4 layers).
//   full: plain 2x2x2 Gauss (locks in bending: A0 too fast).
//   one_point: centroid integration plus a Flanagan-Belytschko-type stiffness on
//     the 12 hourglass modes, scaled by hourglass_coefficient relative to the
//     fully integrated element's hourglass stiffness.
// - Lumped mass rho V / 8 per element corner; leapfrog central difference
//   (v_{n+1/2} = v_{n-1/2} + dt a_n, u_{n+1} = u_n + dt v_{n+1/2}; the initial
//   velocity is v_0, the first kick a half step); the stable step is
//   safety * 2 / omega_max of the element (an upper bound of the grid's
//   omega_max for lumped mass). Eq. 14's min(h)/cL is reported too: for cubes it
//   exceeds the exact limit h/(cL sqrt 3) of the 3-D brick, hence the safety.
// - Absorbing edges: mass-proportional damping c(s) = c_max s^2 over a layer of
//   width w at the outer (non-symmetry) in-plane edges, s = depth / w;
//   c_max = 3 A c_L / w gives a one-way amplitude attenuation ~exp(-A c_L / c_g).
// - Force pulse: a normal force (+x, into the plate) on the front face at the
//   impact point, distributed with the face's bilinear shape functions; halved
//   per symmetry plane through the point (the model carries its share).
// - Surface strains: in-plane gradient of the bilinear face interpolation at
//   (y, z); eps_yz is the tensor component (half the engineering shear), so
//   Eq. 15 reads eps = eps_zz cos^2(th) + eps_yy sin^2(th) + 2 eps_yz sin cos.
//   A gauge on the mirrored side of a symmetry plane is sampled at its mirror
//   image with eps_yz negated.
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/scene.hpp"

namespace hvi::sim::fe {

enum class Integration { incompatible_modes, selective_shear, full, one_point };
enum class Face { top, bottom };  // top: front (impacted) face x = -t/2; bottom: x = +t/2

struct Options {
  Integration integration = Integration::incompatible_modes;
  double hourglass_coefficient = 0.05;  // one_point only
  double safety = 0.9;                  // fraction of the element's critical step 2/omega_max
  double absorbing_width_m = 0.0;       // 0: 20% of the smaller damped in-plane extent
  double absorbing_strength = 4.0;      // A in c_max = 3 A cL / w
  // Verification: both y faces are symmetry planes (a strip carrying
  // straight-crested, plane-strain waves, as in Rayleigh-Lamb theory).
  bool strip_y = false;
  // Cut the SPH region out of the grid when the scene has an SPH near field.
  bool hole = true;
  // Shrink the cut-out by this much on each side (the tie: the SPH particles
  // driven by the FE, within 2h of the region's boundary, must lie inside FE
  // elements). A hole edge on a symmetry plane stays on the plane.
  double hole_inset_m = 0.0;
  // Replaces the pulse of scene.force (force in N as a function of time) when set;
  // the point and direction stay those of the scene.
  std::function<double(double)> force_history;
  int threads = 0;  // 0: OpenMP default from 50,000 elements, 1 below
};

// The uniform grid: nx x ny x nz elements of hx x hy x hz, node (i, j, k) at
// (x0 + i hx, y0 + j hy, z0 + k hz), index (i (ny+1) + j) (nz+1) + k.
struct Grid {
  int nx = 0, ny = 0, nz = 0;
  double hx = 0, hy = 0, hz = 0;
  double x0 = 0, y0 = 0, z0 = 0;
  // Elements j in [hole_j0, hole_j1) x k in [hole_k0, hole_k1) (all i) are cut out
  // (the SPH region, snapped to element boundaries); empty when j0 == j1.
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
// local coordinates there. Inside an element that is one face; on an element
// edge the two on either side, at a node the four around it (fewer where the
// cut-out or the plate's edge takes some), with equal weights summing to one.
// Why: the bilinear faces' strains jump across an edge, and taking the +y/+z
// face alone would move an edge gauge by up to an element (0.18 us of S0
// travel at 1 mm). On a symmetry plane the faces include the mirror images.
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

struct Energy {
  double kinetic_j = 0.0;
  double strain_j = 0.0;
  // By the force pulse and the coupling forces up to t_n (the part of the kick at
  // t_n that acts over [t_n, t_{n+1}] is left for the next step, so that
  // kinetic + strain + dissipated - external_work is conserved exactly).
  double external_work_j = 0.0;
  double dissipated_j = 0.0;  // by the absorbing layer
  double total_j = 0.0;       // kinetic + strain
};

// 24x24 stiffness of one brick hx x hy x hz (node n = 4a + 2b + c for corner
// offsets a, b, c along x, y, z; dof 3n + d), row-major. For tests and studies.
std::vector<double> element_stiffness(double hx, double hy, double hz, double lambda, double mu,
                                      Integration integration, double hourglass_coefficient);

// Bloch analysis of the discretised plate: the straight-crested waves
// exp(i (k z - w t)) (plane strain in y, u_y = 0) of a plate of `layers` bricks
// hx = t / layers through the thickness and hz along z, with the solver's lumped
// mass. Gives the grid's own dispersion curves without a simulation. Modes are
// sorted by omega; symmetric: u_z even and u_x odd about the mid-plane (S modes).
struct BlochMode {
  double omega_rad_s = 0.0;
  bool symmetric = false;
};
std::vector<BlochMode> bloch_modes(const Material& material, double thickness_m, int layers,
                                   double hz, double k_rad_m, const Options& options = {});

class Solver {
 public:
  explicit Solver(const Scene& scene, Options options = {});
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  double stable_dt() const;
  double eq14_dt() const;  // min(h) / cL of the paper's Eq. 14 (no safety)
  // One central-difference step from time() to time() + dt with the forces at
  // time() (internal, pulse, coupling). Variable dt is allowed.
  void advance(double dt);

  double time() const;
  std::size_t steps() const;
  std::size_t elements() const;  // active (not cut out) elements
  std::size_t nodes() const;     // nodes carrying mass
  // Energy at the start of the last step (t_n = time() - dt): kinetic
  // 1/2 m v_{n-1/2}.v_{n+1/2}, strain 1/2 u_n.K u_n (a by-product of the step).
  Energy energy() const;
  // |kinetic + strain + dissipated - work - initial| / max(work, initial, kinetic + strain).
  double energy_error() const;
  std::vector<std::string> effects() const;

  const Grid& grid() const;
  double thickness() const;

  SurfaceStrain surface_strain(double y, double z, Face face) const;
  // The faces meeting at (y, z) within a millionth of an element (GaugeHandle);
  // not covered (no exception) when none is on the FE grid outside the cut-out.
  GaugeLookup find_gauge(double y, double z, Face face) const;
  // find_gauge's handle; InputError (outside the plate, inside the SPH region)
  // when not covered.
  GaugeHandle locate_gauge(double y, double z, Face face) const;
  SurfaceStrain strain(const GaugeHandle& g) const;  // the weighted mean over its faces

  // Node state (index from grid().node()); mass 0 for nodes inside the hole.
  std::array<double, 3> displacement(std::size_t node) const;
  std::array<double, 3> velocity(std::size_t node) const;
  double mass(std::size_t node) const;
  // Whole node fields of component d (0 x, 1 y, 2 z), indexed like displacement():
  // u_{n+1} at time() and the leapfrog velocity v_{n+1/2} of the last step (half a
  // step behind time()).
  const std::vector<double>& displacements(int d) const;
  const std::vector<double>& velocities(int d) const;
  double shear_modulus() const;  // G0 of the plate (Pa)
  // Initial state (before the first step): u, v as functions of the node position.
  using Field = std::function<std::array<double, 3>(double x, double y, double z)>;
  void set_initial_state(const Field& u, const Field& v);

  // Nodes on the boundary of the cut-out SPH region (all i), for the tie.
  const std::vector<std::size_t>& tie_nodes() const;
  // Extra nodal forces (N) acting from the current time on (used by the next
  // advance) and kept until changed; constrained components are ignored.
  void set_coupling_force(std::size_t node, const std::array<double, 3>& f);
  void clear_coupling_forces();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hvi::sim::fe
