// hvi pick: not yet implemented.
#include <fmt/core.h>

#include "apps/hvi/commands.hpp"

namespace hvi::app {

Runner add_pick(CLI::App& app) {
  app.add_subcommand("pick", "(not yet implemented)");
  return [] {
    fmt::print(stderr, "hvi: error: 'pick' is not implemented yet\n");
    return 1;
  };
}

}  // namespace hvi::app
