#pragma once
// The SPH near field of a hypervelocity impact (section 2 of the paper): a
// projectile and the impacted region of the target discretised by particles on
// a cubic lattice, advanced by the SPH forms of Eq. 3 with the models of
// sim/models (EOS, strength, failure) named by the scene.
//
// Geometry (DESIGN.md, Figure 1): x is the plate normal, the plate's mid-plane
// is x = 0, so its front face is x = -thickness/2 and the projectile comes from
// -x. The target particles fill the plate's thickness (an integer number of
// layers, centred on x = 0) and, laterally, the SPH region of
// scene.resolution.sph_region_y_m x sph_region_z_m centred on the impact point
// (0: the whole target size_y x size_z, centred on y = z = 0). The projectile
// (sphere of diameter d, or slab d x d laterally and thickness_m thick) starts
// one spacing (SolverOptions::gap_spacings) in front of the plate, measured
// between the surfaces (each surface lies half a spacing beyond its outermost
// particle centres), moving at velocity_m_s along (cos a, 0, sin a), a =
// angle_deg, aimed at the impact point on the front face. Particle mass is
// rho0 dx^3; h = smoothing_ratio dx, the same for all particles.
//
// Symmetry: physics.symmetry_y (z) puts a mirror plane at y = impact.y_m (z =
// impact.z_m) and keeps only y >= impact.y_m; lateral_periodic makes the side
// faces of the target column (y, z = +-size/2) mirror planes (flyer plate).
// Mirror (ghost) particles within 2h of a plane carry the reflected normal
// velocity and the reflected shear stresses; particles cannot cross a plane.
//
// Formulation (docs/sph.md): continuity density, symmetric momentum and
// energy (total energy conserved by the spatial discretisation), Monaghan
// artificial viscosity and artificial stress, Jaumann-rate hypoelasticity with
// radial return, kick-drift-kick leapfrog with a predicted state for the
// rates, adaptive CFL step. One pair pass per step over a cell list rebuilt every
// step, a gather (each particle sums over its neighbours; results independent
// of the thread count).
//
// Units SI. Symmetric tensors are stored xx, yy, zz, xy, xz, yz (tension
// positive).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/archive.hpp"
#include "par/comm.hpp"
#include "sim/models/failure.hpp"
#include "sim/scene.hpp"

namespace hvi::sim::sph {

// Struct of arrays, one entry per particle, in a fixed order for the life of
// the solver (projectile particles first, then target).
struct Particles {
  std::vector<double> x, y, z;           // m
  std::vector<double> vx, vy, vz;        // m/s
  std::vector<double> rho;               // kg/m^3
  std::vector<double> e;                 // J/kg, specific internal energy
  std::vector<double> p;                 // Pa, compression positive
  std::vector<double> mass;              // kg
  std::vector<double> h;                 // m
  std::array<std::vector<double>, 6> s;  // Pa, deviatoric stress (xx,yy,zz,xy,xz,yz)
  std::vector<double> eps_p;             // effective plastic strain
  std::vector<double> damage;            // 0 intact, 1 failed
  std::vector<double> temperature;       // K (models/thermal.hpp)
  std::vector<double> viscosity_scale;   // of alpha (models/viscosity.hpp), 1: full
  std::vector<std::uint8_t> material;    // 0 projectile, 1 target
  std::vector<double> x0, y0, z0;        // initial position, m

  std::size_t size() const { return x.size(); }
};

struct SolverOptions {
  // Surface-to-surface gap between projectile and plate, in spacings.
  double gap_spacings = 1.0;
  // OpenMP threads for this solver (0: one per 8000 particles, at most
  // omp_get_max_threads(); small problems run faster on one thread).
  int threads = 0;
  // What a particle that failed (physics.failure = principal_stress) still
  // carries (sim/models/failure.hpp): bulk failure, compression only (default,
  // the paper's "can endure compression only"), or a crack across the failed
  // principal direction (Autodyn's directional failure). A scene without
  // strength always has bulk failure. docs/sph-accuracy.md compares them.
  models::FailureResponse failure_response = models::FailureResponse::bulk;
  // The ranks that share the particles (halo.hpp); the results are those of one rank, bit for
  // bit.
  par::Comm comm;
};

struct EnergyBudget {
  double kinetic_j = 0.0;
  double kinetic_free_j = 0.0;  // of the particles that are not driven (the tie's band)
  double internal_j = 0.0;
  // Work done on the particles by imposed (driven) kinematics, so that
  // total_j() is conserved by an exact integrator.
  double boundary_work_j = 0.0;
  // Internal energy the floor added where integration error took e below the principal
  // isentrope (sim/models/thermal.hpp), and how many particle updates it raised.
  double floor_j = 0.0;
  std::size_t floor_events = 0;
  double total_j() const { return kinetic_j + internal_j - boundary_work_j - floor_j; }
};

// Kernel interpolation at a point, Shepard-normalised (sum_j V_j f_j W /
// sum_j V_j W). valid is false where the point sees no material (the kernel
// sum of particle volumes is below 0.3, i.e. outside the body or in a void).
// displacement_gradient[3a+b] = du_a/dx_b with u = x - x0, from a
// first-order-corrected kernel gradient (exact for a linear field).
struct PointSample {
  bool valid = false;
  double p = 0.0, rho = 0.0;
  double vx = 0.0, vy = 0.0, vz = 0.0;
  std::array<double, 6> stress{};  // full stress -p I + s, tension positive
  std::array<double, 9> displacement_gradient{};
};

// A point to sample: fixed, or the current position of the particle it follows.
struct SamplePoint {
  double x = 0.0, y = 0.0, z = 0.0;
  std::optional<std::size_t> follow;
};

// The instruction set of the pair pass's clone this CPU runs: "avx512", "avx2" or "baseline"
// (pair_kernel.hpp; summary.json "sph_simd"). Results agree between clones to round-off.
std::string simd_clone();

class Solver {
 public:
  // Builds the particles of the scene and evaluates the initial rates. Throws
  // InputError for a scene the SPH cannot represent (no particles, spacing not
  // positive, a projectile finer than nothing).
  explicit Solver(const Scene& scene, const SolverOptions& options = {});
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;

  // CFL step (Eq. 14): cfl * h / max_i(c_i + |v_ij|max + 1.2 (alpha c_i +
  // beta mu_i,max)), c^2 = dp/drho + 4G/(3 rho); from the last rate evaluation.
  double stable_dt() const;
  // One leapfrog step. Throws NumericalError("step N, particle i (x,y,z):
  // quantity = value") if a particle state becomes non-finite or unphysical;
  // nothing is written then.
  void advance(double dt);
  // On several ranks the particles are distributed (sim/sph/halo.hpp): between two calls of
  // synchronize() (a collective: every rank calls it at the same step) a rank holds current
  // state only for its own particles and their halo, and particles() and the one-point
  // sample() throw std::logic_error (energy() and the many-point sample() are collectives that
  // need no gathering); save_state() needs a `whole` one (the rates and the models' state as
  // well). On one rank every particle is always current and this does nothing.
  void synchronize(bool whole = false);
  // Whether the particles are distributed, and the particle records this rank has sent to
  // others in the steps' exchanges so far (0 when they are not).
  bool distributed() const;
  std::size_t halo_records_sent() const;
  // Distributed: every rank's tile of the last step in metres ({y0, y1, z0, z1}, rank order)
  // and how often the steps re-cut the tiles; empty and 0 when the particles are not.
  std::vector<std::array<double, 4>> halo_tiles_m() const;
  std::size_t halo_recuts() const;
  double time() const;
  std::size_t steps() const;
  std::size_t size() const;
  const Particles& particles() const;
  double spacing() const;           // lattice spacing dx, m
  double smoothing_length() const;  // h, m
  double front_face_x() const;      // x of the plate's (discretised) front face
  double back_face_x() const;

  // Checkpoint: every field the next step reads (the particles, the last rates, the models'
  // state, time and step count), under "sph/". load_state restores it into a solver built from
  // the same scene, bit for bit (InputError naming the archive for an array of another size),
  // and rebuilds the neighbour structure so that sample() works at once.
  void save_state(io::Archive& archive) const;
  void load_state(const io::Archive& archive);

  // The sums over the particles, in particle order on any rank count (with distributed
  // particles a collective: each rank's terms for its own particles go to every rank).
  EnergyBudget energy() const;
  PointSample sample(double x, double y, double z) const;
  // sample() at each point, in their order. With distributed particles a collective (the same
  // points on every rank): the rank whose tile holds a point (a followed particle's owner)
  // samples it from its own particles and its halo, brought up to date first
  // (Halo::refresh), and every rank receives every sample; the bits are one rank's.
  std::vector<PointSample> sample(std::span<const SamplePoint> points);

  // What runs, in the vocabulary of summary.json: "sph", "shock_eos" |
  // "linear_eos", "steinberg_guinan" | "elastic_plastic",
  // "principal_stress_failure", "thermal_softening", "artificial_viscosity",
  // "artificial_stress", "xsph", "symmetry_y", "symmetry_z", "lateral_periodic".
  std::vector<std::string> effects() const;

  // Tie to the FE far field (issue 5). When scene.physics.far_field == fe and
  // the SPH region is smaller than the plate, the target particles within 2h
  // of the region's lateral boundary (not of a symmetry plane) are "driven".
  // driven_particles() lists their indices (ascending, fixed). After
  // set_driven_state(pos, vel) (3 values per driven particle, xyz, in that
  // order) they move kinematically with the imposed velocity; their other
  // fields evolve as usual. driven_forces() is the SPH force on each driven
  // particle from the last rate evaluation (3 per particle, N). With no FE the
  // list is empty and nothing is evaluated.
  std::span<const std::size_t> driven_particles() const;
  void set_driven_state(std::span<const double> pos, std::span<const double> vel);
  std::vector<double> driven_forces() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hvi::sim::sph
