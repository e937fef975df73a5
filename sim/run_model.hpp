#pragma once
// The solvers a scene names, built and stepped as one model: the SPH near
// field, the FE far field and, when both run, the tie that couples them
// (docs/tie.md). Why a unit of its own: the driver's stepping loop, the gauge
// sampler and the effects report all ask "what runs and where is it now"
// without caring which solvers that is.
//
// Contract: built from a valid Scene (Scene::validate()); at least one solver
// exists. time(), steps() are the leading solver's (SPH if built); advance(dt)
// moves every solver by dt (through the tie when coupled) and adds its CPU
// time to the *_cpu_s counters. effects() is what the built solvers report
// they run, in the summary's vocabulary and order (sim/effects.hpp).
#include <memory>
#include <string>
#include <vector>

#include "sim/fe/solver.hpp"
#include "sim/scene.hpp"
#include "sim/sph/solver.hpp"
#include "sim/tie/coupled.hpp"

namespace hvi::sim {

struct RunModel {
  const Scene& scene;
  std::unique_ptr<sph::Solver> sph;
  std::unique_ptr<fe::Solver> fe;
  std::unique_ptr<tie::Coupled> tie;  // both: declared last, destroyed first

  // threads: OpenMP threads per solver (0: the solvers' default); comm: the ranks that share
  // the solvers' passes (par/comm.hpp; the default is one rank).
  RunModel(const Scene& s, int threads, const par::Comm& comm = {});

  double time() const;
  double stable_dt() const;
  // CPU seconds spent in each solver's (or the tie stepper's) advance.
  double sph_cpu_s = 0.0, fe_cpu_s = 0.0, coupled_cpu_s = 0.0;
  void advance(double dt);
  // The solvers built: "sph", "fe", "tie".
  std::vector<std::string> solvers() const;
  std::size_t steps() const;
  // Energy bookkeeping for the drift check: the conserved total and its scale.
  // (Each reads the solvers' energies once: with distributed particles a collective.)
  struct EnergyCheck {
    double total_j = 0.0, scale_j = 0.0;
  };
  EnergyCheck energy_check() const;
  // Checkpoint of every solver built (and the tie).
  // Every SPH particle current on every rank (sph::Solver::synchronize; a collective).
  // whole: the rates and the models' state too, and every FE node (a checkpoint).
  void synchronize(bool whole = false) {
    if (sph) sph->synchronize(whole);
    if (whole && fe) fe->synchronize();
  }
  // Every FE node current on every rank (fe::Solver::synchronize; a collective): a plate
  // snapshot.
  void synchronize_plate() {
    if (fe) fe->synchronize();
  }
  void save_state(io::Archive& archive) const;
  void load_state(const io::Archive& archive);
  // summary.json's "effects": the solvers' own reports, merged.
  std::vector<std::string> effects() const;
};

}  // namespace hvi::sim
