// hvi simulate: not yet implemented.
#include <fmt/core.h>

#include "apps/hvi/commands.hpp"

namespace hvi::app {

Runner add_simulate(CLI::App& app) {
  app.add_subcommand("simulate", "(not yet implemented)");
  return [] {
    fmt::print(stderr, "hvi: error: 'simulate' is not implemented yet\n");
    return 1;
  };
}

}  // namespace hvi::app
