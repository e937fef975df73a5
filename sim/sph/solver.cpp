// The SPH solver as a leapfrog driver over its units (docs/sim-architecture.md):
//   lattice.hpp       initial state of the scene
//   mirrors.hpp       symmetry planes, a ghost source (ghosts.hpp)
//   cell_list.hpp     the one neighbour structure, shared by the passes and sampling
//   constitutive.hpp  the composed model set (model_set.hpp) and its per-particle state
//   pair_pass.hpp     the pair terms (pair_kernel.hpp) and the kernel correction
//   sampling.hpp      point samples; diagnosis.hpp: blow-up messages
// A step: half kick, drift (mirrors keep particles inside), then the rate evaluation at the
// new positions (predict, ghosts, cells, pair pass, stress rates, CFL step), then the
// second half kick with the constitutive update and failure (finish), then the state check.
#include "sim/sph/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "sim/scene_limits.hpp"
#include "sim/scene_validate.hpp"
#include "sim/sph/cell_list.hpp"
#include "sim/sph/constitutive.hpp"
#include "sim/sph/diagnosis.hpp"
#include "sim/sph/fields.hpp"
#include "sim/sph/ghosts.hpp"
#include "sim/sph/halo.hpp"
#include "sim/sph/lattice.hpp"
#include "sim/sph/pair_pass.hpp"
#include "sim/sph/sampling.hpp"

namespace hvi::sim::sph {
namespace {

constexpr const char* kEscaped = "position (escaped the domain)";

// The scene checks the SPH needs before it builds anything (a Scene built in code skips the
// deck's loader).
void check_scene(const Scene& sc, const SolverOptions& opt) {
  const auto& res = sc.resolution;
  if (!(res.sph_spacing_m > 0) || !std::isfinite(res.sph_spacing_m))
    throw InputError("resolution.sph_spacing_m", "must be positive");
  if (!kSmoothingRatio.contains(res.smoothing_ratio))
    throw InputError("resolution.smoothing_ratio", "must be in " + kSmoothingRatio.str());
  if (!(sc.time.cfl > 0 && sc.time.cfl <= 1.0)) throw InputError("time.cfl", "must be in (0, 1]");
  if (!(sc.target.thickness_m > 0)) throw InputError("target.thickness_m", "must be positive");
  if (sc.projectile.shape == Shape::sphere && !(sc.projectile.diameter_m > 0))
    throw InputError("projectile.diameter_m", "must be positive for a sphere");
  if (sc.projectile.shape == Shape::slab && !(sc.projectile.thickness_m > 0))
    throw InputError("projectile.thickness_m", "must be positive for a slab");
  if (!(opt.gap_spacings >= 0)) throw InputError("gap_spacings", "must be >= 0");
  // The physics' combinations, by the deck's own rules (scene_validate.hpp).
  if (const auto problem = validate(sc.physics, sc)) throw InputError(problem->key, problem->what);
}

InitialState initial_state(const Scene& sc, const SolverOptions& opt) {
  check_scene(sc, opt);
  const double dx = sc.resolution.sph_spacing_m;
  return build_initial_state(sc, dx, sc.resolution.smoothing_ratio * dx, opt.gap_spacings);
}

// Below ~8k particles a step is shorter than the cost of waking threads.
int thread_count(const SolverOptions& opt, std::size_t particles) {
  return opt.threads > 0 ? opt.threads
                         : std::clamp(static_cast<int>(particles / 8000), 1, omp_get_max_threads());
}

PairTerms pair_terms(const Scene& sc, int threads) {
  PairTerms t;
  t.spacing = sc.resolution.sph_spacing_m;
  t.h = sc.resolution.smoothing_ratio * t.spacing;
  t.riemann = sc.physics.riemann_solver;
  if (sc.physics.eos == EosKind::shock)  // a linear EOS has no Hugoniot slope
    t.hugoniot_slope = {sc.projectile.material.hugoniot_slope, sc.target.material.hugoniot_slope};
  // The Riemann solver's pair pressure dissipates in place of the linear viscosity; the
  // quadratic term stays, to keep particles from passing through each other.
  t.viscosity = {t.riemann ? 0.0 : sc.physics.viscosity_alpha, sc.physics.viscosity_beta};
  t.artificial_stress = sc.physics.artificial_stress > 0;
  t.xsph = sc.physics.xsph;
  t.xsph_epsilon = sc.physics.xsph_epsilon;
  t.kernel_correction = sc.physics.kernel_correction;
  t.failed_own_work = sc.physics.failed_own_work && sc.physics.failure != FailureKind::none;
  t.threads = threads;
  return t;
}

models::ViscositySwitch viscosity_switch(const Scene& sc) {
  const auto& ph = sc.physics;
  if (!ph.viscosity_switched()) return {};
  return {ph.viscosity_alpha_min / ph.viscosity_alpha, ph.viscosity_decay, ph.viscosity_gain,
          ph.riemann_solver};
}

}  // namespace

class Solver::Impl {
 public:
  Impl(const Scene& sc, const SolverOptions& options)
      : Impl(sc, options, initial_state(sc, options)) {}
  Impl(const Scene& sc, const SolverOptions& options, InitialState init)
      : scene(sc),
        P(std::move(init.particles)),
        mirrors(init.mirrors),
        front_x(init.front_x),
        back_x(init.back_x),
        threads(thread_count(options, P.size())),
        terms(pair_terms(sc, threads)),
        h(terms.h),
        cfl(sc.time.cfl),
        constitutive(sc, options.failure_response, threads, P),
        pairs(terms),
        visc_switch(viscosity_switch(sc)) {
    if (visc_switch.active())
      std::fill(P.viscosity_scale.begin(), P.viscosity_scale.end(), visc_switch.scale_min);
    driven.list = std::move(init.driven);
    driven.flag.assign(P.size(), 0);
    for (std::size_t i : driven.list) driven.flag[i] = 1;
    rates.reset(P.size());
    predicted.reset(P.size());
    if (!options.comm.serial()) {
      comm = options.comm;
      halo.emplace(comm, P.size(), h, mirrors, threads,
                   std::uint64_t{terms.kernel_correction ? 4u : 2u});
      // Each rank evaluates its own particles, and all of them become current everywhere.
      halo->assign_all(P);
      evaluate_known(0.0, halo->frame());
      fresh = fresh_all = false;
      synchronize(true);
      double smax = 0.0;
      for (double v : rates.signal) smax = std::max(smax, v);
      set_stable_dt(smax);
    } else {
      evaluate(0.0);
    }
  }

  Scene scene;
  Particles P;
  Mirrors mirrors;
  double front_x = 0.0, back_x = 0.0;
  int threads = 1;
  PairTerms terms;  // spacing dx, smoothing length h and the pair terms the scene names
  double h = 0.0, cfl = 0.3;
  Constitutive constitutive;
  PairPass pairs;
  models::ViscositySwitch visc_switch;
  Rates rates;
  PredictedState predicted;
  Ghosts ghosts;
  CellList cells;
  Driven driven;
  double boundary_work = 0.0;
  // Distributed particles (halo.hpp): set when the ranks share the particles, not only the
  // gather. fresh: every particle is current on this rank (always, on one rank).
  par::Comm comm;
  std::optional<Halo> halo;
  bool fresh = true, fresh_all = true;
  double busy_s = 0.0;  // this rank's compute time in the last step (the balance)
  std::vector<double> shared, shared_mine;  // Halo::share's buffers
  std::vector<double> energy_terms;         // fill_energy_terms
  double t = 0.0;
  std::size_t nsteps = 0;
  double dt_stable = 0.0;

  // Rates at the current positions and the state predicted `half` ahead (one rank).
  void evaluate(double half) {
    ghosts.clear();
    mirrors.add_ghosts(P, 2.0 * h, ghosts);
    if (const auto escaped = cells.build(P, ghosts, h))
      detail::fail_particle(P, nsteps + 1, escaped->particle, kEscaped, escaped->distance);
    pairs.cover_all(cells);
    constitutive.predict(P, rates, driven, half, predicted);
    pairs.run(constitutive.has_strength(), P, predicted, ghosts, cells, driven, rates);
    constitutive.stress_rates(predicted, rates);
    double smax = 0.0;
    for (double v : rates.signal) smax = std::max(smax, v);
    set_stable_dt(smax);
  }

  // Eq. 14 from the largest signal speed of the last rate evaluation.
  void set_stable_dt(double max_signal) {
    dt_stable = max_signal > 0 ? cfl * h / max_signal : std::numeric_limits<double>::infinity();
  }

  // The work of the imposed (driven) kinematics over a step dt, from the rates just evaluated.
  void add_boundary_work(double dt) {
    if (!driven.active) return;
    double w = 0.0;
    for (std::size_t i : driven.list)
      w -= dt * P.mass[i] * (rates.ax[i] * P.vx[i] + rates.ay[i] * P.vy[i] + rates.az[i] * P.vz[i]);
    boundary_work += w;
  }

  // Rates at the current positions of this rank's own particles, from the particles it knows
  // (halo.hpp).
  void evaluate_known(double half, const CellFrame& frame) {
    const auto& known = halo->known();
    ghosts.clear();
    mirrors.add_ghosts(P, 2.0 * h, ghosts, known);
    cells.build(P, ghosts, known, frame);
    const Halo::Tile& tile = halo->own_tile();
    pairs.cover(cells, tile.y0, tile.y1, tile.z0, tile.z1);
    constitutive.predict(P, rates, driven, half, predicted, &halo->known_flags());
    const bool strength = constitutive.has_strength();
    pairs.run(strength, P, predicted, ghosts, cells, driven, rates);
    // The owned particles are those of the own cells, in ascending order (memory order).
    constitutive.stress_rates(predicted, rates, &halo->owned());
  }

  // The step of distributed particles: the owned ones are kicked and drifted, exchanged
  // (halo.hpp), evaluated and finished; then one reduction agrees on the time step and on a
  // failure.
  void advance_distributed(double dt) {
    const auto t0 = std::chrono::steady_clock::now();
    const double comm0 = comm.traffic().seconds;
    const double half = 0.5 * dt;
    // The owned list before the exchange is the last step's; the exchange refills it.
    const std::vector<std::uint32_t>& own = halo->owned();
    half_kick(half, constitutive.has_strength(), &own);
    drift(dt, &own);
    const auto frame = halo->exchange(P, rates, constitutive, busy_s);
    if (!frame) fail_escaped();
    evaluate_known(half, *frame);
    constitutive.finish(P, rates, driven, half, own);
    update_viscosity_scale(dt, &own);
    if (driven.active) share_driven_rates();
    add_boundary_work(dt);
    double smax = 0.0;
    for (const std::uint32_t i : own) smax = std::max(smax, rates.signal[i]);
    const auto bad = detail::first_unusable(P, own, threads);
    busy_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() -
             (comm.traffic().seconds - comm0);
    constexpr double none = -std::numeric_limits<double>::infinity();
    double agreed[2] = {smax, bad ? -static_cast<double>(*bad) : none};
    comm.max_in_place(agreed);
    if (agreed[1] > none) {
      const auto first = static_cast<std::size_t>(-agreed[1]);
      const bool mine_is_first = bad && *bad == first;
      const std::string mine = mine_is_first ? detail::unusable_message(P, nsteps + 1, first) : "";
      throw NumericalError(agreed_message(comm, mine_is_first, mine));
    }
    set_stable_dt(agreed[0]);
    fresh = fresh_all = false;
  }

  // The driven particles' accelerations from their owners to every rank: the tie reads them
  // all (driven_forces) and the boundary work sums over them.
  void share_driven_rates() {
    shared_mine.clear();
    for (const std::uint32_t i : halo->owned())
      if (driven.flag[i])
        shared_mine.insert(shared_mine.end(), {double(i), rates.ax[i], rates.ay[i], rates.az[i]});
    halo->share(shared_mine, shared);
    for (std::size_t q = 0; q + 4 <= shared.size(); q += 4) {
      const auto i = static_cast<std::size_t>(shared[q]);
      rates.ax[i] = shared[q + 1], rates.ay[i] = shared[q + 2], rates.az[i] = shared[q + 3];
    }
  }

  // A particle left the cell list's reach: the one farthest (L1) from the origin, as one rank
  // names it.
  [[noreturn]] void fail_escaped() {
    double worst = -1.0;
    std::size_t at = 0;
    for (const std::uint32_t i : halo->owned()) {
      const double d = std::abs(P.x[i]) + std::abs(P.y[i]) + std::abs(P.z[i]);
      if (!(d <= worst)) worst = d, at = i;
    }
    double far = worst;
    comm.max_in_place({&far, 1});
    double first = worst == far ? static_cast<double>(at) : std::numeric_limits<double>::infinity();
    comm.min_in_place({&first, 1});
    const bool mine_is_first = worst == far && static_cast<double>(at) == first;
    const std::string mine =
        mine_is_first ? detail::particle_message(P, nsteps + 1, at, kEscaped, worst) : "";
    throw NumericalError(agreed_message(comm, mine_is_first, mine));
  }

  // Every particle's state current on this rank (a collective with distributed particles),
  // with every rate and the models' state too when `whole`, and the cell list over them all,
  // for the readers of the whole state.
  void synchronize(bool whole) {
    if (!halo || (whole ? fresh_all : fresh)) return;
    halo->synchronize(P, rates, constitutive,
                      whole ? Halo::Content::whole : Halo::Content::particles);
    ghosts.clear();
    mirrors.add_ghosts(P, 2.0 * h, ghosts);
    cells.build(P, ghosts, h);
    fresh = true;
    fresh_all = whole;
  }

  // Particle i's kinetic and internal energy, its floor energy and floor events at
  // energy_terms[kTerms i + 0..3], for the particles `only` names (or all): one loop for the
  // one-rank and the distributed sums, so that both add the same rounded terms.
  static constexpr std::size_t kTerms = 4;
  void fill_energy_terms(const std::vector<std::uint32_t>* only) {
    energy_terms.resize(kTerms * P.size());
    for_particles(only, [&](std::size_t i) {
      double* term = energy_terms.data() + kTerms * i;
      term[0] = 0.5 * P.mass[i] * (P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i] + P.vz[i] * P.vz[i]);
      term[1] = P.mass[i] * P.e[i];
      term[2] = constitutive.floor_j(i);
      term[3] = constitutive.floor_events(i);
    });
  }

  // With distributed particles the terms always come from their owners: a synchronize() of
  // the particles' state alone leaves the others' floor accounts (models' state) stale here.
  EnergyBudget energy_sums() {
    if (!halo) {
      fill_energy_terms(nullptr);
    } else {
      fill_energy_terms(&halo->owned());
      shared_mine.clear();
      for (const std::uint32_t i : halo->owned()) {
        const double* term = energy_terms.data() + kTerms * i;
        shared_mine.push_back(double(i));
        shared_mine.insert(shared_mine.end(), term, term + kTerms);
      }
      halo->share(shared_mine, shared);
      for (std::size_t q = 0; q + kTerms + 1 <= shared.size(); q += kTerms + 1)
        std::copy_n(shared.data() + q + 1, kTerms,
                    energy_terms.data() + kTerms * static_cast<std::size_t>(shared[q]));
    }
    EnergyBudget b;
    double events = 0.0;  // a sum of integers below 2^53: exact
    for (std::size_t i = 0; i < P.size(); ++i) {
      const double* term = energy_terms.data() + kTerms * i;
      b.kinetic_j += term[0];
      if (!driven.flag[i]) b.kinetic_free_j += term[0];
      b.internal_j += term[1];
      b.floor_j += term[2];
      events += term[3];
    }
    b.boundary_work_j = boundary_work;
    b.floor_events = static_cast<std::size_t>(events);
    return b;
  }

  std::vector<PointSample> sample_points(std::span<const SamplePoint> points) {
    std::vector<PointSample> out(points.size());
    auto at = [&](const SamplePoint& q, std::size_t k) {
      if (q.follow)
        out[k] = sample_at(P, ghosts, cells, h, P.x[*q.follow], P.y[*q.follow], P.z[*q.follow]);
      else
        out[k] = sample_at(P, ghosts, cells, h, q.x, q.y, q.z);
    };
    if (!halo || fresh) {
      for (std::size_t k = 0; k < points.size(); ++k) at(points[k], k);
      return out;
    }
    halo->refresh(P, rates, constitutive);
    const auto me = static_cast<std::size_t>(comm.rank());
    constexpr std::size_t kWidth = 7 + 6 + 9;  // k, valid, p, rho, v; stress; displacement gradient
    shared_mine.clear();
    for (std::size_t k = 0; k < points.size(); ++k) {
      const SamplePoint& q = points[k];
      if (q.follow ? !halo->owns(*q.follow) : halo->tile_of(q.y, q.z) != me) continue;
      at(q, k);
      const PointSample& s = out[k];
      shared_mine.insert(shared_mine.end(),
                         {double(k), s.valid ? 1.0 : 0.0, s.p, s.rho, s.vx, s.vy, s.vz});
      shared_mine.insert(shared_mine.end(), s.stress.begin(), s.stress.end());
      shared_mine.insert(shared_mine.end(), s.displacement_gradient.begin(),
                         s.displacement_gradient.end());
    }
    halo->share(shared_mine, shared);
    for (std::size_t q = 0; q + kWidth <= shared.size(); q += kWidth) {
      const double* r = shared.data() + q;
      PointSample& s = out[static_cast<std::size_t>(r[0])];
      s.valid = r[1] != 0.0;
      s.p = r[2], s.rho = r[3], s.vx = r[4], s.vy = r[5], s.vz = r[6];
      std::copy_n(r + 7, 6, s.stress.begin());
      std::copy_n(r + 13, 9, s.displacement_gradient.begin());
    }
    return out;
  }

  void require_fresh(const char* what, bool whole = false) const {
    if (!(whole ? fresh_all : fresh))
      throw std::logic_error(std::string("sph::Solver::") + what +
                             ": the particles are distributed; call synchronize() first");
  }

  // The particles `only` names (ascending), or all of them.
  template <class F>
  void for_particles(const std::vector<std::uint32_t>* only, F&& f) {
    const std::size_t n = only ? only->size() : P.size();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t k = 0; k < n; ++k) f(only ? std::size_t{(*only)[k]} : k);
  }

  void half_kick(double half, bool with_s, const std::vector<std::uint32_t>* only) {
    for_particles(only, [&](std::size_t i) {
      if (!driven.moves(i)) {
        P.vx[i] += half * rates.ax[i];
        P.vy[i] += half * rates.ay[i];
        P.vz[i] += half * rates.az[i];
      }
      P.rho[i] += half * rates.drho[i];
      P.e[i] += half * rates.de[i];
      if (with_s)
        for (int k = 0; k < 6; ++k) P.s[k][i] += half * rates.sdot[k][i];
    });
  }

  // The switch's scales after a step dt, from the compression rate -div v = drho / rho of
  // the rates just evaluated (models/viscosity.hpp).
  void update_viscosity_scale(double dt, const std::vector<std::uint32_t>* only) {
    if (!visc_switch.active()) return;
    for_particles(only, [&](std::size_t i) {
      const double rate = models::switch_source_rate(visc_switch, rates.drho[i] / P.rho[i]);
      P.viscosity_scale[i] = models::next_viscosity_scale(visc_switch, P.viscosity_scale[i], rate,
                                                          predicted.c[i], h, dt);
    });
  }

  void drift(double dt, const std::vector<std::uint32_t>* only) {
    const bool planes = mirrors.any();
    for_particles(only, [&](std::size_t i) {
      P.x[i] += dt * (P.vx[i] + rates.xsph_x[i]);
      P.y[i] += dt * (P.vy[i] + rates.xsph_y[i]);
      P.z[i] += dt * (P.vz[i] + rates.xsph_z[i]);
      if (planes) mirrors.keep_inside(P, i);
    });
  }
};

Solver::Solver(const Scene& scene, const SolverOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {}
Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

double Solver::stable_dt() const {
  return impl_->dt_stable;
}
double Solver::time() const {
  return impl_->t;
}
std::size_t Solver::steps() const {
  return impl_->nsteps;
}
std::size_t Solver::size() const {
  return impl_->P.size();
}
const Particles& Solver::particles() const {
  impl_->require_fresh("particles");
  return impl_->P;
}
double Solver::spacing() const {
  return impl_->terms.spacing;
}
double Solver::smoothing_length() const {
  return impl_->h;
}
double Solver::front_face_x() const {
  return impl_->front_x;
}
double Solver::back_face_x() const {
  return impl_->back_x;
}

void Solver::advance(double dt) {
  Impl& s = *impl_;
  if (!(dt > 0) || !std::isfinite(dt))
    throw NumericalError("step " + std::to_string(s.nsteps + 1) + ": time step " +
                         detail::format_number(dt) + " is not positive");
  if (s.halo) {
    s.advance_distributed(dt);
  } else {
    const double half = 0.5 * dt;
    s.half_kick(half, s.constitutive.has_strength(), nullptr);
    s.drift(dt, nullptr);
    s.evaluate(half);
    s.constitutive.finish(s.P, s.rates, s.driven, half);
    s.update_viscosity_scale(dt, nullptr);
    s.add_boundary_work(dt);
    detail::check_state(s.P, s.nsteps + 1, s.threads);
  }
  s.t += dt;
  ++s.nsteps;
}

namespace {

std::string sph_name(const char* name) {
  std::string s = "sph/";
  s += name;
  return s;
}

// The particle and rate arrays by their checkpoint names.
template <class F>
void for_each_array(Particles& P, Rates& R, F&& f) {
  f("x", P.x), f("y", P.y), f("z", P.z), f("vx", P.vx), f("vy", P.vy), f("vz", P.vz);
  f("rho", P.rho), f("e", P.e), f("p", P.p), f("mass", P.mass), f("h", P.h);
  static constexpr const char* kS[6] = {"s0", "s1", "s2", "s3", "s4", "s5"};
  static constexpr const char* kSdot[6] = {"rate/sdot0", "rate/sdot1", "rate/sdot2",
                                           "rate/sdot3", "rate/sdot4", "rate/sdot5"};
  for (int k = 0; k < 6; ++k) f(kS[k], P.s[k]);
  f("eps_p", P.eps_p), f("damage", P.damage), f("temperature", P.temperature);
  f("x0", P.x0), f("y0", P.y0), f("z0", P.z0);
  f("rate/ax", R.ax), f("rate/ay", R.ay), f("rate/az", R.az), f("rate/drho", R.drho);
  f("rate/de", R.de), f("rate/xsph_x", R.xsph_x), f("rate/xsph_y", R.xsph_y);
  f("rate/xsph_z", R.xsph_z), f("rate/signal", R.signal), f("rate/L", R.L);
  for (int k = 0; k < 6; ++k) f(kSdot[k], R.sdot[k]);
}

}  // namespace

void Solver::synchronize(bool whole) {
  impl_->synchronize(whole);
}
bool Solver::distributed() const {
  return impl_->halo.has_value();
}
std::size_t Solver::halo_records_sent() const {
  return impl_->halo ? impl_->halo->sent_total() : 0;
}
std::vector<std::array<double, 4>> Solver::halo_tiles_m() const {
  std::vector<std::array<double, 4>> out;
  if (impl_->halo)
    for (std::size_t r = 0; r < impl_->halo->tiles().size(); ++r)
      out.push_back(impl_->halo->tile_m(r));
  return out;
}
std::size_t Solver::halo_recuts() const {
  return impl_->halo ? impl_->halo->recuts() : 0;
}

void Solver::save_state(io::Archive& a) const {
  Impl& s = *impl_;
  s.require_fresh("save_state", true);
  // for_each_array hands out the arrays mutable; save only reads them.
  for_each_array(s.P, s.rates,
                 [&](const char* name, const std::vector<double>& v) { a.put(sph_name(name), v); });
  a.put_integers("sph/material", s.P.material);
  a.put("sph/t", s.t);
  a.put("sph/steps", static_cast<double>(s.nsteps));
  a.put("sph/dt_stable", s.dt_stable);
  a.put("sph/boundary_work", s.boundary_work);
  a.put("sph/driven_active", s.driven.active ? 1.0 : 0.0);
  if (s.visc_switch.active()) a.put("sph/viscosity_scale", s.P.viscosity_scale);
  s.constitutive.save_state(a);
}

void Solver::load_state(const io::Archive& a) {
  Impl& s = *impl_;
  const std::size_t n = s.P.size();
  for_each_array(s.P, s.rates, [&](const char* name, std::vector<double>& v) {
    v = a.get(sph_name(name), v.size());
  });
  const auto& material = a.get("sph/material", n);
  for (std::size_t i = 0; i < n; ++i)
    if (material[i] != s.P.material[i])
      throw InputError(a.where, "'sph/material': another particle layout than this scene's");
  s.t = a.scalar("sph/t");
  s.nsteps = a.count("sph/steps");
  s.dt_stable = a.scalar("sph/dt_stable");
  s.boundary_work = a.scalar("sph/boundary_work");
  s.driven.active = a.scalar("sph/driven_active") != 0.0;
  if (s.visc_switch.active()) s.P.viscosity_scale = a.get("sph/viscosity_scale", n);
  s.constitutive.load_state(a, n);
  // The neighbour structure of these positions, as the last rate evaluation left it.
  s.ghosts.clear();
  s.mirrors.add_ghosts(s.P, 2.0 * s.h, s.ghosts);
  if (const auto escaped = s.cells.build(s.P, s.ghosts, s.h))
    throw InputError(a.where, "a particle outside the domain");
  if (s.halo) s.halo->assign_all(s.P);
  s.fresh = s.fresh_all = true;
}

EnergyBudget Solver::energy() const {
  return impl_->energy_sums();
}

PointSample Solver::sample(double x, double y, double z) const {
  const Impl& s = *impl_;
  s.require_fresh("sample");
  return sample_at(s.P, s.ghosts, s.cells, s.h, x, y, z);
}

std::vector<PointSample> Solver::sample(std::span<const SamplePoint> points) {
  return impl_->sample_points(points);
}

// What the units run, in summary.json's words (solver.hpp).

std::vector<std::string> Solver::effects() const {
  const Scene& sc = impl_->scene;
  std::vector<std::string> e{"sph"};
  e.push_back(sc.physics.eos == EosKind::shock ? "shock_eos" : "linear_eos");
  if (sc.physics.strength == StrengthKind::steinberg_guinan) {
    e.push_back("steinberg_guinan");
    if (sc.physics.thermal) e.push_back("thermal_softening");
  } else if (sc.physics.strength == StrengthKind::elastic_plastic) {
    e.push_back("elastic_plastic");
  }
  if (sc.physics.failure == FailureKind::principal_stress) e.push_back("principal_stress_failure");
  if (sc.physics.failure == FailureKind::damage) e.push_back("damage_failure");
  const PairTerms& terms = impl_->terms;
  if (terms.viscosity.active()) e.push_back("artificial_viscosity");
  if (terms.riemann) e.push_back("riemann_solver");
  if (impl_->visc_switch.active()) e.push_back("viscosity_switch");
  if (terms.artificial_stress) e.push_back("artificial_stress");
  if (terms.xsph) e.push_back("xsph");
  if (terms.kernel_correction) e.push_back("kernel_correction");
  if (terms.failed_own_work) e.push_back("failed_own_work");
  if (sc.physics.symmetry_y) e.push_back("symmetry_y");
  if (sc.physics.symmetry_z) e.push_back("symmetry_z");
  if (sc.physics.lateral_periodic) e.push_back("lateral_periodic");
  return e;
}

std::span<const std::size_t> Solver::driven_particles() const {
  return impl_->driven.list;
}

void Solver::set_driven_state(std::span<const double> pos, std::span<const double> vel) {
  Impl& s = *impl_;
  const std::size_t nd = s.driven.list.size();
  if (pos.size() != 3 * nd || vel.size() != 3 * nd)
    throw std::invalid_argument("set_driven_state: expected 3 values per driven particle");
  double w = 0.0;
  for (std::size_t k = 0; k < nd; ++k) {
    const std::size_t i = s.driven.list[k];
    const double v0 = s.P.vx[i] * s.P.vx[i] + s.P.vy[i] * s.P.vy[i] + s.P.vz[i] * s.P.vz[i];
    s.P.x[i] = pos[3 * k], s.P.y[i] = pos[3 * k + 1], s.P.z[i] = pos[3 * k + 2];
    s.P.vx[i] = vel[3 * k], s.P.vy[i] = vel[3 * k + 1], s.P.vz[i] = vel[3 * k + 2];
    const double v1 = s.P.vx[i] * s.P.vx[i] + s.P.vy[i] * s.P.vy[i] + s.P.vz[i] * s.P.vz[i];
    w += 0.5 * s.P.mass[i] * (v1 - v0);
  }
  s.boundary_work += w;
  s.driven.active = nd > 0;
}

std::vector<double> Solver::driven_forces() const {
  const Impl& s = *impl_;
  std::vector<double> f;
  f.reserve(3 * s.driven.list.size());
  for (std::size_t i : s.driven.list) {
    f.push_back(s.P.mass[i] * s.rates.ax[i]);
    f.push_back(s.P.mass[i] * s.rates.ay[i]);
    f.push_back(s.P.mass[i] * s.rates.az[i]);
  }
  return f;
}

}  // namespace hvi::sim::sph
