#pragma once
// Each subcommand registers itself on the app and returns the function that runs
// it once arguments are parsed. A runner returns the exit code; InputError
// propagates to main, which prints one line and exits 2.
#include <functional>

#include <CLI/CLI.hpp>

#include "par/comm.hpp"

namespace hvi::app {

using Runner = std::function<int()>;

Runner add_dispersion(CLI::App& app);
Runner add_pick(CLI::App& app);
Runner add_analyze(CLI::App& app);
Runner add_locate(CLI::App& app);
// simulate and run share their work between the ranks of an MPI run (comm).
Runner add_simulate(CLI::App& app, par::Comm comm);
Runner add_run(CLI::App& app, par::Comm comm);
Runner add_convert(CLI::App& app);
Runner add_events(CLI::App& app);
Runner add_materials(CLI::App& app);
// Under mpirun the ranks share the variants (study/study.hpp).
Runner add_study(CLI::App& app, par::Comm comm);

}  // namespace hvi::app
