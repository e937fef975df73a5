// fe::Solver: construction in named steps (solver_setup.cpp), the step
// (solver_step.cpp), and what the solver tells about its state.
#include "sim/fe/solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"
#include "sim/fe/solver_impl.hpp"

namespace hvi::sim::fe {

Solver::Solver(const Scene& scene, Options options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.opt = std::move(options);
  s.check_scene(scene);
  s.set_material(scene);
  s.build_grid(scene);
  s.cut_out_sph_region(scene);
  s.build_element();
  s.lump_masses();
  s.build_absorbing_layer(scene);
  s.build_force_pulse(scene);
  s.choose_threads();
  s.split_columns();
  for (const auto& p : s.pulse_nodes) s.watch(p.node);
}

Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

double Solver::stable_dt() const {
  return impl_->dt_stable;
}
double Solver::eq14_dt() const {
  return impl_->dt_eq14;
}

void Solver::advance(double dt) {
  impl_->step(dt);
}

double Solver::time() const {
  return impl_->t;
}
std::size_t Solver::steps() const {
  return impl_->nsteps;
}
std::size_t Solver::elements() const {
  return impl_->active_elements;
}
std::size_t Solver::nodes() const {
  return impl_->massive_nodes;
}
const Grid& Solver::grid() const {
  return impl_->g;
}
double Solver::thickness() const {
  return impl_->thickness;
}

Energy Solver::energy() const {
  return impl_->last;
}

double Solver::energy_error() const {
  const Energy e = energy();
  const double ref = std::max({std::abs(e.external_work_j), impl_->initial_energy, e.total_j});
  if (ref <= 0.0) return 0.0;
  return std::abs(e.total_j + e.dissipated_j - e.external_work_j - impl_->initial_energy) / ref;
}

std::vector<std::string> Solver::effects() const {
  std::vector<std::string> out{"fe"};
  if (impl_->pulse) out.push_back("force_pulse");
  if (impl_->absorbing) out.push_back("absorbing_edges");
  // The mirror planes the plate is built with (a strip's are symmetry planes too).
  if (impl_->mirrors.y) out.push_back("symmetry_y");
  if (impl_->mirrors.z) out.push_back("symmetry_z");
  return out;
}

GaugeLookup Solver::find_gauge(double y, double z, Face face) const {
  return find_gauge_faces(impl_->g, impl_->mirrors, y, z, face);
}

GaugeHandle Solver::locate_gauge(double y, double z, Face face) const {
  GaugeLookup found = find_gauge(y, z, face);
  switch (found.coverage) {
    case GaugeCoverage::covered:
      break;
    case GaugeCoverage::off_plate:
      throw InputError("sensors",
                       fmt::format("gauge at ({:g}, {:g}) m lies outside the FE plate", y, z));
    case GaugeCoverage::in_cut_out:
      throw InputError("sensors",
                       fmt::format("gauge at ({:g}, {:g}) m lies inside the SPH region", y, z));
  }
  return std::move(found.handle);
}

SurfaceStrain Solver::strain(const GaugeHandle& h) const {
  for (const auto& c : h.cells)
    for (const std::size_t n : c.nodes) impl_->require_current(n, "a gauge's displacement");
  return gauge_strain(impl_->g, impl_->u[1].data(), impl_->u[2].data(), h);
}

namespace {
template <class F>
void for_probe_nodes(const Grid& g, const ProbeHandle& h, F&& f) {
  for (const auto& c : h.cells)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int e = 0; e < 2; ++e) f(g.node(c.i + a, c.j + b, c.k + e));
}
}  // namespace

void Solver::watch_nodes(const std::vector<std::size_t>& nodes) {
  for (const std::size_t n : nodes) impl_->watch(n);
}
void Solver::watch(const GaugeHandle& h) {
  for (const auto& c : h.cells)
    for (const std::size_t n : c.nodes) impl_->watch(n);
}
void Solver::watch(const ProbeHandle& h) {
  for_probe_nodes(impl_->g, h, [&](std::size_t n) { impl_->watch(n); });
}
void Solver::synchronize() {
  impl_->gather_fields();
}

ProbeHandle Solver::find_probe(double x, double y, double z) const {
  return find_probe_cells(impl_->g, x, y, z);
}

PointSample Solver::probe(const ProbeHandle& h) const {
  const Impl& s = *impl_;
  for_probe_nodes(s.g, h, [&](std::size_t n) { s.require_current(n, "a probe's state"); });
  const double* u[3] = {s.u[0].data(), s.u[1].data(), s.u[2].data()};
  const double* v[3] = {s.v[0].data(), s.v[1].data(), s.v[2].data()};
  return probe_cells(s.g, {s.lambda, s.mu, s.rho}, u, v, h);
}

PointSample Solver::probe(double x, double y, double z) const {
  return probe(find_probe(x, y, z));
}

SurfaceStrain Solver::surface_strain(double y, double z, Face face) const {
  return strain(locate_gauge(y, z, face));
}

std::array<double, 3> Solver::displacement(std::size_t n) const {
  const std::array<double, 3> out{impl_->u[0].at(n), impl_->u[1].at(n), impl_->u[2].at(n)};
  impl_->require_current(n, "the displacement");
  return out;
}
std::array<double, 3> Solver::velocity(std::size_t n) const {
  const std::array<double, 3> out{impl_->v[0].at(n), impl_->v[1].at(n), impl_->v[2].at(n)};
  impl_->require_current(n, "the velocity");
  return out;
}
double Solver::mass(std::size_t n) const {
  return impl_->mass.at(n);
}
const std::vector<double>& Solver::displacements(int d) const {
  impl_->require_whole("the displacements");
  return impl_->u[static_cast<std::size_t>(d)];
}
const std::vector<double>& Solver::velocities(int d) const {
  impl_->require_whole("the velocities");
  return impl_->v[static_cast<std::size_t>(d)];
}
double Solver::shear_modulus() const {
  return impl_->mu;
}

void Solver::set_initial_state(const Field& uf, const Field& vf) {
  Impl& s = *impl_;
  if (s.nsteps > 0) throw InputError("fe::Solver", "set_initial_state after the first step");
  const Grid& g = s.g;
  for (int i = 0; i <= g.nx; ++i)
    for (int j = 0; j <= g.ny; ++j)
      for (int k = 0; k <= g.nz; ++k) {
        const std::size_t n = g.node(i, j, k);
        const auto p = g.position(i, j, k);
        const auto uu = uf ? uf(p[0], p[1], p[2]) : std::array<double, 3>{};
        const auto vv = vf ? vf(p[0], p[1], p[2]) : std::array<double, 3>{};
        for (int d = 0; d < 3; ++d) {
          // Constrained or massless components stay at rest.
          const bool free = s.im[d][n] > 0.0;
          s.u[d][n] = free ? uu[static_cast<std::size_t>(d)] : 0.0;
          s.v[d][n] = free ? vv[static_cast<std::size_t>(d)] : 0.0;
        }
      }
}

const std::vector<std::size_t>& Solver::tie_nodes() const {
  return impl_->tie;
}

void Solver::set_coupling_force(std::size_t node, const std::array<double, 3>& f) {
  Impl& s = *impl_;
  if (node >= s.n_nodes)
    throw InputError("fe::Solver", "coupling force on a node that does not exist");
  auto& slot = s.coupling_slot[node];
  s.watch(node);  // its work is summed on every rank
  if (slot < 0) {
    slot = static_cast<std::ptrdiff_t>(s.coupling.size());
    s.coupling.push_back({node, f});
  } else {
    s.coupling[static_cast<std::size_t>(slot)].f = f;
  }
}

void Solver::clear_coupling_forces() {
  Impl& s = *impl_;
  for (const auto& c : s.coupling) s.coupling_slot[c.node] = -1;
  s.coupling.clear();
}

void Solver::save_state(io::Archive& a) const {
  const Impl& s = *impl_;
  s.require_whole("a checkpoint");
  static constexpr const char* kU[3] = {"fe/u0", "fe/u1", "fe/u2"};
  static constexpr const char* kV[3] = {"fe/v0", "fe/v1", "fe/v2"};
  for (int d = 0; d < 3; ++d) a.put(kU[d], s.u[d]), a.put(kV[d], s.v[d]);
  a.put("fe/t", s.t);
  a.put("fe/dt_last", s.dt_last);
  a.put("fe/steps", static_cast<double>(s.nsteps));
  a.put("fe/work", s.work);
  a.put("fe/work_ahead", s.work_ahead);
  a.put("fe/dissipated", s.dissipated);
  a.put("fe/initial_energy", s.initial_energy);
  a.put("fe/last", {s.last.kinetic_j, s.last.strain_j, s.last.external_work_j, s.last.dissipated_j,
                    s.last.total_j});
}

void Solver::load_state(const io::Archive& a) {
  Impl& s = *impl_;
  static constexpr const char* kU[3] = {"fe/u0", "fe/u1", "fe/u2"};
  static constexpr const char* kV[3] = {"fe/v0", "fe/v1", "fe/v2"};
  for (int d = 0; d < 3; ++d) {
    s.u[d] = a.get(kU[d], s.u[d].size());
    s.v[d] = a.get(kV[d], s.v[d].size());
  }
  s.fields_current = true;
  s.t = a.scalar("fe/t");
  s.dt_last = a.scalar("fe/dt_last");
  s.nsteps = a.count("fe/steps");
  s.work = a.scalar("fe/work");
  s.work_ahead = a.scalar("fe/work_ahead");
  s.dissipated = a.scalar("fe/dissipated");
  s.initial_energy = a.scalar("fe/initial_energy");
  const auto& last = a.get("fe/last", 5);
  s.last = {last[0], last[1], last[2], last[3], last[4]};
}

}  // namespace hvi::sim::fe
