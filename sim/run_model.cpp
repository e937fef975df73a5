#include "sim/run_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/cpu_clock.hpp"
#include "sim/effects.hpp"

namespace hvi::sim {

RunModel::RunModel(const Scene& s, int threads, const par::Comm& comm) : scene(s) {
  if (s.physics.near_field == NearField::sph) {
    sph::SolverOptions so;
    so.threads = threads;
    so.comm = comm;
    sph = std::make_unique<sph::Solver>(s, so);
  }
  if (s.physics.far_field == FarField::fe) {
    fe::Options fo;
    fo.threads = threads;
    fo.comm = comm;
    // The tie: the SPH band within 2h of the region's edge lies inside FE elements.
    if (sph) {
      fo.hole_inset_m = tie::hole_inset_m(s, *sph);
      fo.hole_edges = tie::hole_edges(s, *sph);
    }
    fe = std::make_unique<fe::Solver>(s, fo);
  }
  if (sph && fe)
    tie = std::make_unique<tie::Coupled>(*sph, *fe, s.time.fe_subcycling, s.time.fe_step_fraction);
}

double RunModel::time() const {
  return sph ? sph->time() : fe->time();
}

double RunModel::stable_dt() const {
  if (tie) return tie->stable_dt();
  double dt = std::numeric_limits<double>::infinity();
  if (sph) dt = std::min(dt, sph->stable_dt());
  if (fe) dt = std::min(dt, fe->stable_dt());
  return dt;
}

void RunModel::advance(double dt) {
  if (tie) {
    CpuScope c(coupled_cpu_s);
    tie->advance(dt);
    return;
  }
  if (sph) {
    CpuScope c(sph_cpu_s);
    sph->advance(dt);
  }
  if (fe) {
    CpuScope c(fe_cpu_s);
    fe->advance(dt);
  }
}

std::vector<std::string> RunModel::solvers() const {
  std::vector<std::string> v;
  if (sph) v.emplace_back("sph");
  if (fe) v.emplace_back("fe");
  if (tie) v.emplace_back("tie");
  return v;
}

std::size_t RunModel::steps() const {
  return sph ? sph->steps() : fe->steps();
}

RunModel::EnergyCheck RunModel::energy_check() const {
  if (tie) {
    const auto e = tie->energy();
    return {e.total_j, e.scale_j};
  }
  EnergyCheck c;
  if (sph) {
    const auto en = sph->energy();
    c.total_j += en.total_j();
    c.scale_j += en.kinetic_j + en.internal_j;
  }
  if (fe) {
    const auto en = fe->energy();
    c.total_j += en.total_j + en.dissipated_j - en.external_work_j;
    c.scale_j += std::max(en.total_j, std::abs(en.external_work_j));
  }
  return c;
}

std::vector<std::string> RunModel::effects() const {
  std::vector<std::vector<std::string>> reports;
  if (sph) reports.push_back(sph->effects());
  if (fe) {
    std::vector<std::string> far = fe->effects();
    // A far field alone is the linear-elastic plate; beside SPH the near
    // field's material model is the one the summary names.
    if (!sph) far.emplace_back("linear_elastic");
    reports.push_back(std::move(far));
  }
  if (tie) {
    reports.push_back({"sph_fe_tie"});
    if (tie->subcycling()) reports.push_back({"fe_subcycling"});
  }
  return merge_effects(reports);
}

void RunModel::save_state(io::Archive& a) const {
  if (sph) sph->save_state(a);
  if (fe) fe->save_state(a);
  if (tie) tie->save_state(a);
}

void RunModel::load_state(const io::Archive& a) {
  if (sph) sph->load_state(a);
  if (fe) fe->load_state(a);
  if (tie) tie->load_state(a);
}

}  // namespace hvi::sim
