#pragma once
// Far field of the hybrid model (paper section 2.2): the plate outside the SPH
// near field as explicit 8-node linear hexahedra ("bricks") on one uniform grid.
//
// Why explicit and structured: the far field only carries elastic Lamb waves
// over a large plate, so the cost is the element force per step. On a uniform
// grid (sim/fe/grid.hpp) every element is the same brick (sim/fe/element.hpp):
// its stiffness is computed once, the hot loop (sim/fe/element_kernel.hpp)
// needs no connectivity and vectorises along z.
//
// The pieces, one header each: grid.hpp (mesh and indexing), grid_locate.hpp
// (which element holds a point), element.hpp (the brick, integration rules,
// Walsh blocks), element_kernel.hpp (the line-of-elements force), options.hpp,
// gauge.hpp (surface strain gauges), probe.hpp (a point's strain, stress,
// velocity), force_pulse.hpp (the prescribed pulse),
// bloch.hpp (the grid's dispersion); solver_impl.hpp is the solver's state.
//
// Maths contract.
// - Coordinates (DESIGN.md): x is the plate normal, the plate spans
//   x in [-t/2, t/2] (x = -t/2 is the impacted "top"/front face), y and z are
//   in-plane; the plate is centred at y = z = 0. A symmetry plane y = impact.y_m
//   (z = impact.z_m) makes the grid start at the plane with the normal
//   displacement of its nodes fixed to zero.
// - Linear elasticity, K = rho0 c0^2 and G0 of the material; small strain; the
//   integration rule is Options::integration (element.hpp).
// - Lumped mass rho V / 8 per element corner; leapfrog central difference
//   (v_{n+1/2} = v_{n-1/2} + dt a_n, u_{n+1} = u_n + dt v_{n+1/2}; the initial
//   velocity is v_0, the first kick a half step); the stable step is
//   safety * 2 / omega_max of the element (an upper bound of the grid's
//   omega_max for lumped mass). Eq. 14's min(h)/cL is reported too: for cubes it
//   exceeds the exact limit h/(cL sqrt 3) of the 3-D brick, hence the safety.
// - Absorbing edges: mass-proportional damping c(s) = c_max s^2 over a layer of
//   width w at the outer (non-symmetry) in-plane edges, s = depth / w;
//   c_max = 3 A c_L / w gives a one-way amplitude attenuation ~exp(-A c_L / c_g).
// - Force pulse: force_pulse.hpp. Surface strains: gauge.hpp.
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/archive.hpp"
#include "sim/fe/bloch.hpp"
#include "sim/fe/element.hpp"
#include "sim/fe/gauge.hpp"
#include "sim/fe/grid.hpp"
#include "sim/fe/options.hpp"
#include "sim/fe/probe.hpp"
#include "sim/scene.hpp"

namespace hvi::sim::fe {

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
  // What runs, in summary.json's words: "fe", "force_pulse", "absorbing_edges",
  // "symmetry_y", "symmetry_z" (the mirror planes the plate is built with).
  std::vector<std::string> effects() const;

  // Checkpoint: node displacements and velocities, time, step count, the last step and the
  // energy accounts, under "fe/". load_state restores them into a solver built from the same
  // scene (InputError naming the archive for another node count).
  void save_state(io::Archive& archive) const;
  void load_state(const io::Archive& archive);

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

  // Strain, stress, velocity at (x, y, z) in model coordinates (probe.hpp);
  // valid = false, not an exception, off the grid or in the cut-out.
  PointSample probe(double x, double y, double z) const;
  // The same in two halves, for a point read at many times: its cells, then the
  // reading (not covered: valid = false).
  ProbeHandle find_probe(double x, double y, double z) const;
  PointSample probe(const ProbeHandle& h) const;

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

  // Over several ranks (Options::comm) a rank updates only the nodes of its own rows, so
  // another rank's nodes are stale on it after a step, except those watched: every step shares
  // them with every rank. Register what is read at every step (the tie's nodes, the gauges'
  // and probes' cells; the pulse's and the coupling forces' nodes are watched by the solver);
  // the same calls on every rank. synchronize() (a collective) makes every node current on
  // every rank, for the readers of whole fields (snapshots, checkpoints). Reading a node that
  // is not current throws std::logic_error. One rank: all no-ops.
  void watch_nodes(const std::vector<std::size_t>& nodes);
  void watch(const GaugeHandle& g);
  void watch(const ProbeHandle& h);
  void synchronize();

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
