#pragma once
// Tie-type bonding of the SPH near field to the FE far field (paper section
// 2.2, issue 5): one stepper that advances both solvers together so that a wave
// leaving the SPH impact region runs on into the hex plate.
//
// Why this form: the FE grid is built with its cut-out shrunk by 2h (plus half
// an element for the snapping, hole_inset_m() below; fe::Options::hole_inset_m), so the SPH
// particles within 2h of the SPH region's lateral boundary (sph::Solver::driven_particles(), the
// band whose kernel reaches outside the region) lie inside FE elements. Those particles are the
// overlap: their kinematics belongs to the FE, their forces belong to the SPH. Each driven particle
// is bound, at its reference position X, to the element holding it with the trilinear shape
// functions N_a(X) (sum_a N_a = 1).
//
// Maths contract, one step of dt from t_n (both solvers are leapfrogs on the
// same clock):
//   1. F_k = SPH force on driven particle k at t_n (from the last rate
//      evaluation); nodal coupling force f_a = sum_k N_a(X_k) F_k. As the N_a
//      sum to one, sum_a f_a = sum_k F_k: the FE receives exactly the impulse
//      the free SPH particles lose (pair forces are antisymmetric).
//   2. Driven particles: x_k = X_k + sum_a N_a u_a(t_n), then fe.advance(dt)
//      (v_{n+1/2}, u_{n+1}), then v_k = sum_a N_a v_a(n+1/2); the SPH drift
//      x += dt v puts them at X + N u_{n+1}, the FE's own position.
//   3. sph.advance(dt) (driven particles are not kicked).
// Momentum: P = sum_free m v (SPH, t_{n+1}) + sum_nodes m v_{n+1/2} (FE) +
// (dt/2) sum_k F_k(t_{n+1}) (the half kick the FE has not yet taken) is
// conserved to round-off by this scheme (the FE's leapfrog uses
// (dt_{n-1} + dt_n)/2 for its kick, as the SPH's two half kicks do). The
// driven particles' own mass is not counted: the FE carries that inertia.
// Energy: E = K_free + U (SPH internal energy of all particles) + FE (kinetic +
// strain + dissipated) - (FE external work - coupling work), where the
// coupling work sum_n dt sum_k F_k . v_k is the energy the FE received through
// the tie; the SPH loses the same power F_k . v_k through its driven band, so
// E is the conserved quantity of the coupled model (the FE force pulse, if
// any, is the only external work).
// Time step: stable_dt() = min of the two solvers' stable steps.
//
// FE sub-cycling (time.fe_subcycling): the FE takes its own step Delta (time.fe_step_fraction of
// its stable step) and the SPH
// sub-steps within it (n equal sub-steps, n the fewest within the SPH's CFL step, re-chosen
// after each). Over the FE step the driven particles move with N v_{n+1/2}, so the SPH drift
// still ends them at X + N u_{n+1}. The impulse the band receives in each SPH half kick,
// F_k(t_j) dt_j / 2, is booked in J_k; the FE's kick at t_n (length h) takes the force
// N_a I_k / h with I_k = J_k + F_k(t_n) Delta / 2 (the force now over the first half of the
// coming step, as a centred kick needs), and J_k -= I_k, so the next kick corrects what that
// half actually brought. The FE receives exactly the impulse the free particles lose, so
// P = sum_free m v + sum_nodes m v_{n+1/2} + sum_k J_k is conserved to round-off; with one
// sub-step per FE step the scheme is the single-rate one. The FE then costs one step per Delta
// instead of one per SPH step.
#include <array>
#include <cstddef>
#include <vector>

#include "sim/fe/solver.hpp"
#include "sim/sph/solver.hpp"

namespace hvi::sim::tie {

struct Energy {
  double sph_kinetic_free_j = 0.0;  // SPH kinetic energy of the non-driven particles
  double sph_internal_j = 0.0;      // SPH internal energy, all particles
  double sph_floor_j = 0.0;         // of it, what the SPH energy floor added
  double fe_j = 0.0;                // FE kinetic + strain + dissipated
  double coupling_work_j = 0.0;     // work of the tie forces on the FE
  double pulse_work_j = 0.0;        // FE external work other than the tie (force pulse)
  double total_j = 0.0;             // the conserved sum (see the header)
  double scale_j = 0.0;             // magnitude for relative errors: K + U + FE
};

// The FE cut-out inset that puts every driven particle inside an FE element:
// 2h plus half an element (the FE snaps the cut-out's edges to the nearest
// element boundary, which may move an edge outward by half an element).
double hole_inset_m(const Scene& scene, const sph::Solver& sph);

// The cut-out edge by edge (fe::Options::hole_edges): each tied edge of the SPH region goes
// to the last element boundary before the plane between the driven particles' volumes and
// the free ones', keeping every driven particle on the FE side. The FE then overlaps no free
// particle (whose mass would count twice) and leaves at most half an element of the band
// uncovered. With 0.4 mm particles on 1 mm elements the inset rule above put the edge 0.8 mm
// into the free particles and a plane pulse reflected 23 % from the tie; this rule, 6 %
// (docs/tie.md). Edges on a symmetry plane or the plate's edge stay unset.
std::array<fe::Options::HoleEdge, 4> hole_edges(const Scene& scene, const sph::Solver& sph);

class Coupled {
 public:
  // Binds every driven particle to its FE element. Throws InputError when a
  // driven particle lies outside the FE grid or in its cut-out (the FE was not
  // built with hole_inset_m >= 2h). The solvers must outlive the stepper.
  // subcycling: the FE step is fe_step_fraction of the FE's stable step (time.fe_step_fraction).
  Coupled(sph::Solver& sph, fe::Solver& fe, bool subcycling = false, double fe_step_fraction = 1.0);
  bool subcycling() const { return subcycling_; }

  // Checkpoint: the tie's work accounts, last step and step count, under "tie/" (the solvers
  // save their own state).
  void save_state(io::Archive& archive) const;
  void load_state(const io::Archive& archive);

  double stable_dt() const;
  void advance(double dt);  // both solvers from time() to time() + dt
  double time() const;
  std::size_t steps() const;
  std::size_t driven() const;  // number of tied particles

  std::array<double, 3> momentum() const;  // the conserved P of the header, kg m/s
  Energy energy() const;

  // Process CPU seconds (all threads, sim/cpu_clock.hpp) advance() has spent in
  // sph::Solver::advance, in fe::Solver::advance, and in the rest of advance()
  // (the tie: force transfer, driven-band kinematics, coupling work). The three
  // add up to the CPU time of all advance() calls.
  double sph_cpu_s() const;
  double fe_cpu_s() const;
  double tie_cpu_s() const;

 private:
  struct Bond {
    std::array<std::size_t, 8> slot{};  // index into nodes_
    std::array<double, 8> w{};          // N_a(X)
    std::array<double, 3> x0{};         // reference position
  };
  sph::Solver& sph_;
  fe::Solver& fe_;
  std::vector<std::size_t> nodes_;  // distinct FE nodes carrying tie forces
  std::vector<Bond> bonds_;         // one per driven particle, in driven order
  std::vector<char> is_driven_;     // per SPH particle
  double coupling_work_ = 0.0;
  double coupling_ahead_ = 0.0;  // part of coupling_work_ acting after the FE's energy time
  double last_dt_ = 0.0;
  bool subcycling_ = false;
  double fe_step_fraction_ = 1.0;
  std::vector<double> owed_;  // sub-cycling: impulse on the band not yet handed to the FE (3/bond)
  void advance_subcycled(double dt);
  void set_coupling_forces(const std::vector<double>& per_bond, double scale);
  void fe_step_and_band(double dt);
  std::size_t steps_ = 0;
  double sph_cpu_s_ = 0.0, fe_cpu_s_ = 0.0, advance_cpu_s_ = 0.0;
  // Scratch.
  std::vector<double> pos_, vel_;
  std::vector<std::array<double, 3>> node_f_;
};

}  // namespace hvi::sim::tie
