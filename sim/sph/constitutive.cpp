// Constitutive update of the SPH particles (constitutive.hpp).
#include "sim/sph/constitutive.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

#include "sim/models/tensor.hpp"

namespace hvi::sim::sph {

using models::FailureMode;
using models::Sym6;
using models::XX, models::YY, models::ZZ;

Constitutive::Constitutive(const Scene& sc, models::FailureResponse response, int threads,
                           const Particles& P)
    : models_(pick_models(sc)),
      artificial_stress_{sc.physics.artificial_stress},
      crack_response_(response == models::FailureResponse::crack),
      threads_(threads) {
  const Material* mats[2] = {&sc.projectile.material, &sc.target.material};
  std::visit(
      [&](const auto& m) {
        for (std::size_t k = 0; k < 2; ++k) thermal_[k] = models::thermal_table(m.eos[k], *mats[k]);
      },
      models_);
  const std::size_t n = P.size();
  y_hard_.assign(n, 0.0);
  floor_j_.assign(n, 0.0);
  floor_n_.assign(n, 0.0);
  failure_.reset(n);
  std::visit(
      [&](const auto& m) {
        using Str = typename std::decay_t<decltype(m)>::strength_type;
        if constexpr (has_strength_v<Str>)
          for (std::size_t i = 0; i < n; ++i) y_hard_[i] = hardened(m.str[P.material[i]], 0.0);
      },
      models_);
}

void Constitutive::predict(const Particles& P, const Rates& R, const Driven& D, double half,
                           PredictedState& Q, const std::vector<std::uint8_t>* only) const {
  const std::uint8_t* flags = only ? only->data() : nullptr;
  std::visit([&](const auto& m) { predict_with(m, P, R, D, half, Q, flags); }, models_);
}

void Constitutive::finish(Particles& P, const Rates& R, const Driven& D, double half) {
  std::visit([&](const auto& m) { finish_with(m, P, R, D, half, nullptr); }, models_);
}

void Constitutive::finish(Particles& P, const Rates& R, const Driven& D, double half,
                          const std::vector<std::uint32_t>& only) {
  std::visit([&](const auto& m) { finish_with(m, P, R, D, half, &only); }, models_);
}

void Constitutive::pack_state(std::size_t i, double* out) const {
  out[0] = y_hard_[i];
  out[1] = static_cast<double>(failure_.mode[i]);
  for (std::size_t k = 0; k < 3; ++k) out[2 + k] = failure_.crack_normal[3 * i + k];
  out[5] = floor_j_[i];
  out[6] = floor_n_[i];
}

void Constitutive::unpack_state(std::size_t i, const double* in) {
  y_hard_[i] = in[0];
  failure_.mode[i] = static_cast<models::FailureMode>(static_cast<int>(in[1]));
  for (std::size_t k = 0; k < 3; ++k) failure_.crack_normal[3 * i + k] = in[2 + k];
  floor_j_[i] = in[5];
  floor_n_[i] = in[6];
}

template <class M>
void Constitutive::predict_with(const M& m, const Particles& P, const Rates& R, const Driven& D,
                                double half, PredictedState& Q, const std::uint8_t* only) const {
  using Str = typename M::strength_type;
  constexpr bool kStr = has_strength_v<Str>;
  constexpr bool kSoft = std::is_same_v<typename M::failure_type, models::CrackSofteningFailure>;
  const std::size_t n = P.size();
  const bool as = artificial_stress_.active();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (only && !only[i]) continue;
    const int mat = P.material[i];
    const double hk = D.moves(i) ? 0.0 : half;
    Q.vx[i] = P.vx[i] + hk * R.ax[i];
    Q.vy[i] = P.vy[i] + hk * R.ay[i];
    Q.vz[i] = P.vz[i] + hk * R.az[i];
    const double rho = P.rho[i] + half * R.drho[i];
    const double e = P.e[i] + half * R.de[i];
    Q.rho[i] = rho;
    const auto st = models::evaluate(m.eos[mat], rho, e);
    double p = st.p;
    const bool bulk = failure_.failed(i);
    double c2 = st.c2;
    Sym6 sig{};
    if constexpr (kStr) {
      Sym6 s;
      for (int k = 0; k < 6; ++k) s[k] = P.s[k][i] + half * R.sdot[k][i];
      models::ThermalState th;
      if constexpr (reads_temperature_v<Str>) th = models::thermal_state(thermal_[mat], rho, e);
      const auto gy = strength_of(m.str[mat], p, rho / m.eos[mat].rho0, th, y_hard_[i]);
      if (bulk) {
        s = Sym6{};
      } else {
        models::radial_return(s, gy.Y, gy.G);
      }
      Q.G[i] = bulk ? 0.0 : gy.G;
      c2 += 4.0 * Q.G[i] / (3.0 * rho);
      sig = s;
    }
    if (bulk) p = std::max(p, 0.0);
    if constexpr (kSoft && !kStr)
      p = std::max(p, -models::tensile_strength(m.fail[mat], P.damage[i]));
    sig[XX] -= p, sig[YY] -= p, sig[ZZ] -= p;
    if constexpr (kStr) {
      if constexpr (kSoft) sig = models::tension_cut_off(m.fail[mat], sig, P.damage[i]).sigma;
      if (failure_.cracked(i)) sig = models::through_crack(sig, failure_.normal(i));
      const double q = models::trace(sig) / 3.0;
      for (int k = 0; k < 6; ++k) Q.S[k][i] = sig[k] - (k < 3 ? q : 0.0);
    }
    Q.c[i] = std::sqrt(c2);
    if constexpr (kStr) {
      for (int k = 0; k < 6; ++k) Q.sigma[k][i] = sig[k];
    } else {
      Q.sigma[0][i] = -p;
    }
    if (as) {
      if constexpr (kStr) {
        const Sym6 r = models::artificial_stress(artificial_stress_, sig, rho);
        for (int k = 0; k < 6; ++k) Q.R[k][i] = r[k];
      } else {
        Q.R[0][i] = models::artificial_pressure(artificial_stress_, p, rho);
      }
    }
  }
}

void Constitutive::stress_rates(const PredictedState& Q, Rates& R,
                                const std::vector<std::uint32_t>* only) const {
  if (!has_strength()) return;
  auto rate = [&](std::size_t i) {
    Sym6 s;
    for (int k = 0; k < 6; ++k) s[k] = Q.S[k][i];
    const Sym6 r = models::jaumann_rate(s, &R.L[9 * i], Q.G[i]);
    for (int k = 0; k < 6; ++k) R.sdot[k][i] = r[k];
  };
  const std::size_t n = only ? only->size() : Q.G.size();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t k = 0; k < n; ++k) rate(only ? (*only)[k] : k);
}

template <class M>
void Constitutive::finish_with(const M& m, Particles& P, const Rates& R, const Driven& D,
                               double half, const std::vector<std::uint32_t>* only) {
  using Str = typename M::strength_type;
  using Fail = typename M::failure_type;
  constexpr bool kStr = has_strength_v<Str>;
  constexpr bool kSoft = std::is_same_v<Fail, models::CrackSofteningFailure>;
  constexpr bool kFail = !std::is_same_v<Fail, models::NoFailure> && !kSoft;
  const std::size_t n = P.size(), count = only ? only->size() : n;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t at = 0; at < count; ++at) {
    const std::size_t i = only ? (*only)[at] : at;
    const int mat = P.material[i];
    if (!D.moves(i)) {
      P.vx[i] += half * R.ax[i];
      P.vy[i] += half * R.ay[i];
      P.vz[i] += half * R.az[i];
    }
    P.rho[i] += half * R.drho[i];
    const double e_kicked = P.e[i] + half * R.de[i];
    double e = e_kicked;
    const double rho = P.rho[i];
    const auto th = models::floored_state(thermal_[mat], rho, e);
    if (e != e_kicked) {
      floor_j_[i] += P.mass[i] * (e - e_kicked);
      floor_n_[i] += 1.0;
    }
    P.e[i] = e;
    P.temperature[i] = th.T;
    const auto st = models::evaluate(m.eos[mat], rho, e);
    double p = st.p;
    Sym6 s{};
    if constexpr (kStr) {
      for (int k = 0; k < 6; ++k) s[k] = P.s[k][i] + half * R.sdot[k][i];
      if (!failure_.failed(i)) {
        const auto gy = strength_of(m.str[mat], p, rho / m.eos[mat].rho0, th, y_hard_[i]);
        const double dep = models::radial_return(s, gy.Y, gy.G);
        if (dep > 0.0) {
          P.eps_p[i] += dep;
          y_hard_[i] = hardened(m.str[mat], P.eps_p[i]);
        }
      }
    }
    if constexpr (kFail) {
      FailureMode& mode = failure_.mode[i];
      if (mode != FailureMode::failed) {
        Sym6 sig = s;
        sig[XX] -= p, sig[YY] -= p, sig[ZZ] -= p;
        if (mode == FailureMode::cracked) {
          models::rotate_with_spin(&failure_.crack_normal[3 * i], &R.L[9 * i], 2.0 * half);
          sig = models::through_crack(sig, failure_.normal(i));
        }
        if (models::fails(m.fail[mat], sig)) {
          P.damage[i] = 1.0;
          // A fluid (no strength model) carries an isotropic stress only: a
          // crack in it is bulk failure.
          if (kStr && crack_response_ && mode == FailureMode::intact) {
            mode = FailureMode::cracked;
            const auto nv = models::max_principal_direction(sig);
            for (int k = 0; k < 3; ++k) failure_.crack_normal[3 * i + k] = nv[k];
            sig = models::through_crack(sig, nv);
          } else {
            mode = FailureMode::failed;
          }
        }
        if (mode == FailureMode::cracked) {
          p = -models::trace(sig) / 3.0;
          for (int k = 0; k < 6; ++k) s[k] = sig[k] + (k < 3 ? p : 0.0);
        }
      }
    }
    if constexpr (kSoft) {
      // The opening strain on the softening branch is the normal strain rate across the crack
      // (in a fluid the volumetric rate): the elastic part, sigma_f / E, is below 1%.
      const auto& f = m.fail[mat];
      if constexpr (kStr) {
        Sym6 sig = s;
        sig[XX] -= p, sig[YY] -= p, sig[ZZ] -= p;
        const auto cut = models::tension_cut_off(f, sig, P.damage[i]);
        if (cut.cracking) {
          const double opening = 2.0 * half * models::normal_strain_rate(&R.L[9 * i], cut.normal);
          P.damage[i] = models::grown_damage(f, P.damage[i], opening);
          p = -models::trace(cut.sigma) / 3.0;
          for (int k = 0; k < 6; ++k) s[k] = cut.sigma[k] + (k < 3 ? p : 0.0);
        }
      } else {
        const double cap = models::tensile_strength(f, P.damage[i]);
        if (-p > cap) {
          P.damage[i] = models::grown_damage(f, P.damage[i], -2.0 * half * R.drho[i] / rho);
          p = -cap;
        }
      }
    }
    if (failure_.failed(i)) {
      s = Sym6{};
      p = std::max(p, 0.0);
    }
    if constexpr (kStr)
      for (int k = 0; k < 6; ++k) P.s[k][i] = s[k];
    P.p[i] = p;
  }
}

void Constitutive::save_state(io::Archive& a) const {
  a.put("sph/floor_j", floor_j_);
  a.put("sph/floor_events", floor_n_);
  a.put("sph/y_hard", y_hard_);
  std::vector<double> mode(failure_.mode.size());
  for (std::size_t i = 0; i < mode.size(); ++i) mode[i] = static_cast<double>(failure_.mode[i]);
  a.put("sph/failure_mode", std::move(mode));
  a.put("sph/crack_normal", failure_.crack_normal);
}

void Constitutive::load_state(const io::Archive& a, std::size_t n) {
  floor_j_ = a.get("sph/floor_j", n);
  floor_n_ = a.get("sph/floor_events", n);
  for (std::size_t i = 0; i < n; ++i)
    if (!(floor_j_[i] >= 0.0) || !(floor_n_[i] >= 0.0) || floor_n_[i] != std::floor(floor_n_[i]))
      throw InputError(a.where,
                       "'sph/floor_j', 'sph/floor_events': expected counts and energies >= 0");
  if (!y_hard_.empty()) y_hard_ = a.get("sph/y_hard", n);
  if (!failure_.mode.empty()) {
    const auto& mode = a.get("sph/failure_mode", n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!(mode[i] == 0 || mode[i] == 1 || mode[i] == 2))
        throw InputError(a.where, "'sph/failure_mode': expected 0, 1 or 2");
      failure_.mode[i] = static_cast<models::FailureMode>(static_cast<int>(mode[i]));
    }
    failure_.crack_normal = a.get("sph/crack_normal", 3 * n);
  }
}

}  // namespace hvi::sim::sph
