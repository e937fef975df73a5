// hvi analyze: not yet implemented.
#include <fmt/core.h>

#include "apps/hvi/commands.hpp"

namespace hvi::app {

Runner add_analyze(CLI::App& app) {
  app.add_subcommand("analyze", "(not yet implemented)");
  return [] {
    fmt::print(stderr, "hvi: error: 'analyze' is not implemented yet\n");
    return 1;
  };
}

}  // namespace hvi::app
