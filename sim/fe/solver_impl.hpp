#pragma once
// Internal to the FE far field: the state of fe::Solver (its Impl), shared by
// the files that build it (solver_setup.cpp), step it (solver_step.cpp) and
// read it (solver.cpp).
//
// Why one struct of plain arrays: the step streams over whole node fields
// (structure of arrays, one vector per component) and the setup steps each fill
// a few of them; member functions name the steps instead of one long
// constructor.
#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

#include "sim/fe/element.hpp"
#include "sim/fe/force_pulse.hpp"
#include "sim/fe/gauge.hpp"
#include "sim/fe/grid.hpp"
#include "sim/fe/options.hpp"
#include "sim/fe/solver.hpp"
#include "sim/scene.hpp"

namespace hvi::sim::fe {

struct Solver::Impl {
  Options opt;
  Grid g;
  double thickness = 0, rho = 0, lambda = 0, mu = 0, cl = 0;
  double dt_stable = 0, dt_eq14 = 0;
  detail::WalshBlocks blocks;
  std::size_t n_nodes = 0, active_elements = 0, massive_nodes = 0;
  std::vector<double> u[3], v[3], a[3], im[3];  // a: nodal force K u (scratch)
  std::vector<double> mass;
  std::vector<double> damp;  // mass-proportional coefficient (1/s); empty when off
  std::vector<std::size_t> tie;
  // Element segments per (i, j) line: [kb, ke) pairs.
  std::vector<std::pair<int, int>> segments_plain, segments_hole;
  std::vector<std::vector<double>> buffers;  // per thread
  int threads = 1;
  // The ranks' element columns: rank r computes j in [columns[r], columns[r + 1]) (one rank, or
  // a grid of fewer columns than ranks: every rank computes all).
  std::vector<std::size_t> columns;
  std::vector<double> row_buffer, mine, all;  // exchange buffers
  // The update's energy sums (strain, kinetic, dissipated) per line of nodes (i, j): every
  // line summed along k by the rank that owns it, the lines added in index order on every
  // rank, so the totals have the same bits on any rank and thread count.
  std::vector<double> line_sums;
  // Over several ranks a rank updates only the nodes of its own rows (owned_row_first/last);
  // the others' nodes it holds are stale, but for the watched ones (the tie's, the pulse's,
  // the gauges' and probes': read on every rank at every step), which every step shares, and
  // for the boundary rows its elements read. synchronize() makes every node current.
  std::vector<std::size_t> watched;
  std::vector<unsigned char> is_watched;   // per node (distributed only)
  std::vector<std::size_t> watched_order;  // the watched nodes grouped by owner rank
  std::vector<std::size_t> watched_first;  // rank r's in watched_order: [first[r], first[r + 1])
  std::vector<std::size_t> share_counts;   // values each rank sends at a step
  bool share_plan_stale = true;
  bool fields_current = true;  // every node current on this rank
  // The modelled part of the plate in-plane (from a symmetry plane, if any).
  double ylo = 0, yhi = 0, zlo = 0, zhi = 0;
  double uncovered[4] = {0, 0, 0, 0};  // per cut-out edge: depth of the band left uncovered, m
  MirrorPlanes mirrors;                // y: a symmetry plane at y_m (also for strip_y), z likewise
  bool sym_ymax = false;               // strip_y: the far y face is a symmetry plane too
  bool absorbing = false;
  // Loads.
  bool pulse = false;
  std::vector<NodalForce> pulse_nodes;  // unit-force weights (x component)
  std::function<double(double)> history;
  std::vector<NodalForce> coupling;
  std::vector<std::ptrdiff_t> coupling_slot;  // node -> index in coupling, or -1
  // State.
  double t = 0, dt_last = 0;  // dt_last: the previous step (0 before the first)
  Energy last;                // energy at the start of the last step
  std::size_t nsteps = 0;
  double work = 0, work_ahead = 0, dissipated = 0, initial_energy = 0;
  std::vector<double> v_ext;  // scratch: v_{n-1/2} of the forced nodes

  // Construction, in this order (solver_setup.cpp); each throws InputError for
  // what the FE cannot represent.
  void check_scene(const Scene& scene);         // an FE far field with a plate and sizes > 0
  void set_material(const Scene& scene);        // Lame constants, c_L, thickness
  void build_grid(const Scene& scene);          // layers, extents, symmetry planes
  void cut_out_sph_region(const Scene& scene);  // the hole and the element segments
  void build_element();                         // Walsh blocks, stable step
  void lump_masses();                           // masses, constraints, tie nodes
  void add_mass(std::size_t node, double m);    // to a node that has mass
  void build_absorbing_layer(const Scene& scene);
  void build_force_pulse(const Scene& scene);
  void choose_threads();  // and the per-thread line buffers
  void split_columns();   // columns, from the elements per column

  // One step (solver_step.cpp).
  void step(double dt);
  void internal_forces();                          // a[d] = K u (force, before conversion)
  void column_forces(int colour, int j0, int j1);  // the columns of one colour in [j0, j1)
  bool distributed() const { return columns.size() > 2; }
  // Whose rows this rank updates (every rank all of them when not distributed).
  std::size_t my_share() const {
    return distributed() ? static_cast<std::size_t>(opt.comm.rank()) : 0;
  }
  // Rows of nodes [j0, j1] of field f as one span per component and i: pack (to_buffer) or
  // unpack; returns the end of the span in buffer.
  double* copy_rows(std::vector<double> (&f)[3], int j0, int j1, double* buffer, bool to_buffer);
  void pass_boundary_rows(std::vector<double> (&f)[3], bool out_lower, bool out_upper, int tag);
  bool owns_lower_row() const;  // the rows this rank shares with the ranks below and above
  bool owns_upper_row() const;
  void exchange_boundary_rows();  // after colour 0: the partial sums of the shared rows
  int owned_row_first(std::size_t rank) const;
  int owned_row_last(std::size_t rank) const;  // inclusive
  int row_owner(int j) const;
  std::size_t owned_lines(std::size_t rank) const;  // (nx + 1) x its rows
  std::vector<NodalForce> external_forces(double time) const;
  template <bool Damped>
  void update(double dt, const std::vector<NodalForce>& ext);
  // After the update (solver_share.cpp): the boundary rows' u to the rank beside, the watched
  // nodes' u and v and the line sums to every rank.
  void share_after_update();
  void exchange_boundary_displacements();
  void plan_sharing();
  void watch(std::size_t node);
  bool current(std::size_t node) const;
  void require_current(std::size_t node, const char* what) const;
  void require_whole(const char* what) const;  // every node current
  void gather_fields();                        // every node current on every rank
};

}  // namespace hvi::sim::fe
