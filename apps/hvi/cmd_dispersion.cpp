// hvi dispersion: not yet implemented.
#include <fmt/core.h>

#include "apps/hvi/commands.hpp"

namespace hvi::app {

Runner add_dispersion(CLI::App& app) {
  app.add_subcommand("dispersion", "(not yet implemented)");
  return [] {
    fmt::print(stderr, "hvi: error: 'dispersion' is not implemented yet\n");
    return 1;
  };
}

}  // namespace hvi::app
