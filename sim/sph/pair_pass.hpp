#pragma once
// The SPH pair terms of one rate evaluation: the continuity, momentum and energy sums of Eq. 3
// (docs/sph.md), the velocity gradient, the XSPH correction and the CFL signal speed, gathered
// per particle over the cell list (the loop itself is pair_kernel.hpp).
//
// Contract: run() reads the predicted state, the ghosts and the cell list of the same
// positions, and overwrites every rate of every real particle (Rates, fields.hpp; sdot is left
// to the constitutive update). Packing copies each slot's neighbour data (mirrored for a ghost
// by its signs, ghosts.hpp) into sorted structure-of-arrays. Which terms run is fixed at
// construction from the scene: artificial stress and XSPH only when named, and with
// physics.kernel_correction the corrected pass (kernel_correction.cpp): kernel moments
// M_i, B_i = M_i^-1, the stress term through C_i = sigma_i / rho_i^2 B_i, then L <- L B and
// drho = -rho tr(L B). Results do not depend on the thread count.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "par/comm.hpp"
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
  int threads = 1;
  // The ranks that share the gather (par/comm.hpp): each gathers a contiguous range of the
  // occupied cells, balanced by their particle counts, and the rates are exchanged whole.
  par::Comm comm;
};

class PairPass {
 public:
  explicit PairPass(const PairTerms& terms);
  ~PairPass();
  PairPass(PairPass&&) noexcept;
  PairPass& operator=(PairPass&&) noexcept;

  // strength: the model set carries a deviatoric stress (6 stress components per slot).
  void run(bool strength, const Particles& particles, const PredictedState& predicted,
           const Ghosts& ghosts, const CellList& cells, const Driven& driven, Rates& rates);

 private:
  template <bool Str>
  void pack(const Particles& P, const PredictedState& Q, const Ghosts& G, const CellList& C);
  template <bool Str, bool AS, bool XS>
  void rates(const Particles& P, const PredictedState& Q, const Ghosts& G, const CellList& C,
             const Driven& D, Rates& R);
  template <bool Str, bool AS, bool XS, bool KC>
  void gather(const CellList& C, std::size_t n, Rates& R);
  void correct_kernel(const PredictedState& Q, const Ghosts& G, const CellList& C, const Driven& D,
                      Rates& R, std::size_t n);
  void apply_correction(const PredictedState& Q, Rates& R, std::size_t n);
  detail::PassContext context(const CellList& C, std::size_t n, Rates& R);
  // This rank's cells [first, second) of the split of the occupied cells between the ranks.
  std::pair<std::size_t, std::size_t> share(const CellList& C, std::size_t n);
  // Every rank's rates of its cells' particles, to every rank (strength: L; xsph: xsph_*).
  void exchange(const CellList& C, std::size_t n, bool strength, bool xsph, Rates& R);

  PairTerms terms_;
  double inv_w_dx_ = 0.0;
  // Neighbour data per sorted slot (pair_kernel.hpp's SlotData).
  std::vector<double> vx_, vy_, vz_, m_, rho_, c_, vol_, vs_;
  std::array<std::vector<double>, 9> a_;  // 6 (sigma / rho^2) or 9 (C, kernel correction)
  std::array<std::vector<double>, 6> r_;  // artificial stress / rho^2
  // Kernel correction: moments M and B = M^-1, 6 per particle, symmetric; the stencil rows
  // of the moments pass, reused by the pair pass after it.
  std::vector<double> moments_, inverse_;
  std::vector<std::pair<std::size_t, std::size_t>> row_cache_;
  std::vector<std::uint8_t> row_count_;
  bool rows_cached_ = false;
  std::vector<detail::Scratch> scratch_;  // per thread, neighbour lists
  std::vector<std::size_t> cell_bounds_;  // the ranks' cell ranges of the last split
  std::vector<double> mine_, all_;        // exchange buffers
};

}  // namespace hvi::sim::sph
