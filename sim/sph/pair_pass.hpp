#pragma once
// The SPH pair terms of one rate evaluation: the continuity, momentum and energy sums of Eq. 3
// (docs/sph.md), the velocity gradient, the XSPH correction and the CFL signal speed, gathered
// per particle over the cell list (the loop itself is pair_kernel.hpp).
//
// Contract: split() and run() read the ghosts and the cell list of the same positions, run()
// the predicted state of the particles reads() names, and after exchange() every rate of every
// real particle is overwritten (Rates, fields.hpp; sdot is the constitutive update's, and on
// several ranks it is exchanged with the rest; one rank: run() writes them all). Packing copies
// each slot's neighbour data (mirrored for a ghost by its signs, ghosts.hpp) into sorted
// structure-of-arrays. Which terms run is fixed at construction from the scene: artificial stress
// and XSPH only when named, and with physics.kernel_correction the corrected pass
// (kernel_correction.cpp): kernel moments M_i, B_i = M_i^-1, the stress term through C_i = sigma_i
// / rho_i^2 B_i, then L <- L B and drho = -rho tr(L B). Results do not depend on the thread count.
#include <array>
#include <chrono>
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
  bool failed_own_work = false;    // physics.failed_own_work (pair_kernel.hpp's energy split)
  // physics.riemann_solver: the pair pressure of a two-shock Riemann problem (pair_kernel.hpp,
  // GS) in place of the linear viscosity; it needs each material's Hugoniot slope s (Us-up).
  bool riemann = false;
  std::array<double, 2> hugoniot_slope{};  // projectile, target (Particles::material)
  int threads = 1;
  // The ranks that share the gather (par/comm.hpp): each gathers a contiguous range of the
  // occupied cells, balanced by their cost (PairPass::balance), and the rates are exchanged
  // whole.
  par::Comm comm;
  // The particles are distributed (halo.hpp): each rank holds current state only for its own
  // particles and their halo, gathers its own cells (own()) and exchanges no rates.
  bool halo = false;
  // The caller reads the predicted state of every particle (the viscosity switch's update):
  // the ranks then predict all of them, not only the slots their gather reads.
  bool predict_all = false;
};

class PairPass {
 public:
  explicit PairPass(const PairTerms& terms);
  ~PairPass();
  PairPass(PairPass&&) noexcept;
  PairPass& operator=(PairPass&&) noexcept;

  // A rate evaluation on several ranks (one rank: everything is this rank's):
  // 1. split(): this rank's cells, and the slots their gather reads (its cells and the 2 cell
  //    layers around them, in key order one contiguous range);
  // 2. the caller predicts the particles of reads() (nullptr: all);
  // 3. run(): packs those slots and gathers this rank's cells (strength: 6 stress components
  //    per slot). The kernel-corrected pass, which reads every slot, exchanges and corrects
  //    there too;
  // 4. the caller computes ds/dt of the particles of computed() (nullptr: all);
  // 5. exchange(): every rank's rates, ds/dt included, to every rank.
  // Each rate is computed by one rank with the operations of a one-rank run: the same bits.
  void split(const CellList& cells, const Ghosts& ghosts, std::size_t particles);
  const std::vector<std::uint8_t>* reads() const { return restricted_ ? &reads_ : nullptr; }
  // In place of split() with distributed particles: this rank gathers the occupied cells of
  // keys [key0, key1), and packs every slot of its cell list (its particles, their halo and
  // ghosts).
  void own(const CellList& cells, std::uint64_t key0, std::uint64_t key1, std::size_t particles);
  void run(bool strength, const Particles& particles, const PredictedState& predicted,
           const Ghosts& ghosts, const CellList& cells, const Driven& driven, Rates& rates);
  const std::vector<std::uint32_t>* computed() const {
    return pending_ || owns_ ? &computed_ : nullptr;
  }
  void exchange(const CellList& cells, std::size_t particles, bool strength, Rates& rates);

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
  // Every rank's rates of its cells' particles, to every rank (strength: L, and sdot when
  // with_sdot; xsph: xsph_*).
  void exchange_rates(const CellList& C, std::size_t n, bool strength, bool with_sdot, Rates& R);
  // cell_bounds_ from the cells' weights and the ranks' last timings.
  void balance(const CellGrid& g, const std::vector<double>& weight);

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
  std::vector<detail::Scratch> scratch_;        // per thread, neighbour lists
  std::vector<std::size_t> cell_bounds_;        // the ranks' cell ranges of the last split
  std::size_t first_cell_ = 0, last_cell_ = 0;  // this rank's
  std::size_t first_slot_ = 0, last_slot_ = 0;  // the slots its gather reads
  bool restricted_ = false;                     // reads_ holds: several ranks, plain pass
  std::vector<std::uint8_t> reads_;             // per particle: its slot or a ghost is read
  bool pending_ = false;                        // rates gathered, not yet exchanged
  bool owns_ = false;                           // own() set the range
  std::vector<std::uint32_t> computed_;         // this rank's cells' particles, slot order
  std::vector<double> mine_, all_;              // exchange buffers
  // balance(): per rank, the last step's time from split() to the exchange and its gather's
  // (smoothed), the first cell key and the weight of its cells at the last split.
  std::vector<double> busy_s_, gather_s_, weight_of_;
  std::vector<std::uint64_t> first_key_;
  double gather_time_s_ = 0.0;  // this rank's last gather
  std::chrono::steady_clock::time_point split_at_{};
  bool balanced_ = false;  // busy_s_ and gather_s_ hold every rank's timings
};

}  // namespace hvi::sim::sph
