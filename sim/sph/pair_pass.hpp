#pragma once
// The SPH pair terms of one rate evaluation: the continuity, momentum and energy sums of Eq. 3
// (docs/sph.md), the velocity gradient, the XSPH correction and the CFL signal speed, gathered
// per particle over the cell list (the loop itself is pair_kernel.hpp).
//
// Contract: cover() or cover_all() and run() read the ghosts and the cell list of the same
// positions, run() the predicted state of every particle in the cell list, and run() overwrites
// every rate of the particles of the covered cells (Rates, fields.hpp; sdot is the constitutive
// update's). On several ranks the cell list holds a rank's own particles and their halo, and it
// covers the cells of its own particles (halo.hpp). Packing copies
// each slot's neighbour data (mirrored for a ghost by its signs, ghosts.hpp) into sorted
// structure-of-arrays. Which terms run is fixed at construction from the scene: artificial stress
// and XSPH only when named, and with physics.kernel_correction the corrected pass
// (kernel_correction.cpp): kernel moments M_i, B_i = M_i^-1, the stress term through C_i = sigma_i
// / rho_i^2 B_i, then L <- L B and drho = -rho tr(L B). Results do not depend on the thread count.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/models/viscosity.hpp"
#include "sim/sph/cell_list.hpp"
#include "sim/sph/fields.hpp"
#include "sim/sph/ghosts.hpp"
#include "sim/sph/solver.hpp"

namespace hvi::sim::sph {

namespace detail {
struct PassContext;
struct Scratch;
}  // namespace detail

struct PairTerms {
  double h = 0.0;        // smoothing length
  double spacing = 0.0;  // dx, for the artificial stress weight W(r) / W(dx)
  models::MonaghanViscosity viscosity;
  bool artificial_stress = false;
  bool xsph = false;
  double xsph_epsilon = 0.0;
  bool kernel_correction = false;  // strength models only
  bool failed_own_work = false;    // physics.failed_own_work (pair_kernel.hpp's energy split)
  // physics.riemann_solver: the pair pressure of a two-shock Riemann problem (pair_kernel.hpp,
  // GS) in place of the linear viscosity; it needs each material's Hugoniot slope s (Us-up).
  bool riemann = false;
  std::array<double, 2> hugoniot_slope{};  // projectile, target (Particles::material)
  int threads = 1;
};

class PairPass {
 public:
  explicit PairPass(const PairTerms& terms);
  ~PairPass();
  PairPass(PairPass&&) noexcept;
  PairPass& operator=(PairPass&&) noexcept;

  // The cells whose particles' rates run() gathers: every occupied cell, or those of the
  // columns [y0, y1) x [z0, z1) (a rank's tile, halo.hpp). Either way every slot is packed.
  void cover_all(const CellList& cells);
  void cover(const CellList& cells, std::uint64_t y0, std::uint64_t y1, std::uint64_t z0,
             std::uint64_t z1);
  void run(bool strength, const Particles& particles, const PredictedState& predicted,
           const Ghosts& ghosts, const CellList& cells, const Driven& driven, Rates& rates);

 private:
  template <bool Str>
  void pack(const Particles& P, const PredictedState& Q, const Ghosts& G, const CellList& C);
  template <bool Str, bool AS, bool XS>
  void rates(const Particles& P, const PredictedState& Q, const Ghosts& G, const CellList& C,
             const Driven& D, Rates& R);
  template <bool Str, bool AS, bool XS, bool KC, bool GS>
  void gather(const CellList& C, std::size_t n, Rates& R);
  template <bool Str, bool AS, bool XS, bool KC>
  void gather_pressure(const CellList& C, std::size_t n, Rates& R);
  void correct_kernel(const PredictedState& Q, const Ghosts& G, const CellList& C, const Driven& D,
                      Rates& R, std::size_t n);
  void apply_correction(const PredictedState& Q, Rates& R, std::size_t n);
  detail::PassContext context(const CellList& C, std::size_t n, Rates& R);

  PairTerms terms_;
  double inv_w_dx_ = 0.0;
  // Neighbour data per sorted slot (pair_kernel.hpp's SlotData).
  std::vector<double> vx_, vy_, vz_, m_, rho_, c_, vol_, vs_;
  std::array<std::vector<double>, 9> a_;  // 6 (sigma / rho^2) or 9 (C, kernel correction)
  std::array<std::vector<double>, 6> r_;  // artificial stress / rho^2
  // Riemann solver: the Hugoniot slope s and rho c (packed, not formed in the pair loop, where a
  // fused multiply-add could round the two sides of a pair differently).
  std::vector<double> slope_, impedance_;
  std::vector<double> pressure_;  // and with the correction: p, B per slot
  std::array<std::vector<double>, 6> slot_inverse_;
  // Kernel correction: moments M and B = M^-1, 6 per particle, symmetric; the stencil rows
  // of the moments pass, reused by the pair pass after it.
  std::vector<double> moments_, inverse_;
  std::vector<std::pair<std::size_t, std::size_t>> row_cache_;
  std::vector<std::uint8_t> row_count_;
  bool rows_cached_ = false;
  std::vector<detail::Scratch> scratch_;  // per thread, neighbour lists
  // The covered cells: ranges of occupied cells, one per z column of a tile (x runs fastest
  // in a key, then y, so a column's y range is one range of keys).
  std::vector<std::pair<std::size_t, std::size_t>> covered_;
  std::vector<std::uint32_t> covered_cells_;  // flattened, when there are several ranges
};

}  // namespace hvi::sim::sph
