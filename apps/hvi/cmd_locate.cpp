// hvi locate: not yet implemented.
#include <fmt/core.h>

#include "apps/hvi/commands.hpp"

namespace hvi::app {

Runner add_locate(CLI::App& app) {
  app.add_subcommand("locate", "(not yet implemented)");
  return [] {
    fmt::print(stderr, "hvi: error: 'locate' is not implemented yet\n");
    return 1;
  };
}

}  // namespace hvi::app
