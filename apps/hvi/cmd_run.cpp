// hvi run: not yet implemented.
#include <fmt/core.h>

#include "apps/hvi/commands.hpp"

namespace hvi::app {

Runner add_run(CLI::App& app) {
  app.add_subcommand("run", "(not yet implemented)");
  return [] {
    fmt::print(stderr, "hvi: error: 'run' is not implemented yet\n");
    return 1;
  };
}

}  // namespace hvi::app
