#pragma once
// The constitutive update of the SPH particles: the composed model set (model_set.hpp) applied
// particle by particle, with the per-particle state the models keep (the work-hardened yield
// and the failure state, models/failure.hpp). Three entry points per step:
// - predict: the state the pair pass reads, v, rho, e, s advanced `half` with the last rates
//   (half = dt/2; 0 at setup), then EOS, strength (radial return on a copy) and the stress a
//   failed or cracked particle still carries; sigma, its deviator, c (with 4G/3rho) and the
//   artificial stress R (models/artificial_stress.hpp);
// - stress_rates: ds/dt from the new velocity gradient (Jaumann, models/strength.hpp);
// - finish: the second half kick of v, rho, e, s with the new rates, then EOS, temperature
//   (models/thermal.hpp, with the energy floor), radial return with hardening, and failure
//   (crack or bulk, then permanent).
// A particle the FE drives (Driven) gets no velocity kick of its own. Each loop is one
// instantiation per model set: no model the scene does not name is evaluated.
#include <array>
#include <cstdint>
#include <vector>

#include "core/archive.hpp"
#include "sim/models/artificial_stress.hpp"
#include "sim/models/failure.hpp"
#include "sim/models/thermal.hpp"
#include "sim/sph/fields.hpp"
#include "sim/sph/model_set.hpp"
#include "sim/sph/solver.hpp"

namespace hvi::sim::sph {

class Constitutive {
 public:
  Constitutive(const Scene& scene, models::FailureResponse response, int threads,
               const Particles& particles);

  // only: the particles to predict (flag per particle), or nullptr for all of them.
  void predict(const Particles& particles, const Rates& rates, const Driven& driven, double half,
               PredictedState& predicted, const std::vector<std::uint8_t>* only = nullptr) const;
  // only: the particles whose ds/dt to compute, or nullptr for all of them.
  void stress_rates(const PredictedState& predicted, Rates& rates,
                    const std::vector<std::uint32_t>* only = nullptr) const;
  void finish(Particles& particles, const Rates& rates, const Driven& driven, double half);
  // The same for the particles of `only` (ascending) alone.
  void finish(Particles& particles, const Rates& rates, const Driven& driven, double half,
              const std::vector<std::uint32_t>& only);
  // Energy the floor of models/thermal.hpp added to particle i (J) and how many of its updates
  // it raised, since the start. Kept per particle, they travel with it between ranks, and their
  // totals (Solver::energy) are sums in particle order whoever owns the particles.
  double floor_j(std::size_t i) const { return floor_j_[i]; }
  double floor_events(std::size_t i) const { return floor_n_[i]; }
  // The per-particle state the models keep, as kStateWidth values (the records of halo.hpp).
  static constexpr std::size_t kStateWidth = 7;
  void pack_state(std::size_t i, double* out) const;
  void unpack_state(std::size_t i, const double* in);

  bool has_strength() const { return sph::has_strength(models_); }
  const AnyModels& models() const { return models_; }
  const models::FailureState& failure() const { return failure_; }
  // The state the models keep between steps, under "sph/" (Solver::save_state).
  void save_state(io::Archive& a) const;
  void load_state(const io::Archive& a, std::size_t particles);

 private:
  template <class M>
  void predict_with(const M& m, const Particles& P, const Rates& R, const Driven& D, double half,
                    PredictedState& Q, const std::uint8_t* only) const;
  template <class M>
  void finish_with(const M& m, Particles& P, const Rates& R, const Driven& D, double half,
                   const std::vector<std::uint32_t>* only);

  AnyModels models_;
  std::array<models::ThermalTable, 2> thermal_;
  std::vector<double> floor_j_, floor_n_;  // per particle (floor_j, floor_events)
  models::ArtificialStress artificial_stress_;
  bool crack_response_ = false;
  int threads_ = 1;
  std::vector<double> y_hard_;  // work-hardened yield factor, per particle
  models::FailureState failure_;
};

}  // namespace hvi::sim::sph
