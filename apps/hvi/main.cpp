// hvi: from a hypervelocity impact (simulated or measured) to a located spot.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <glog/logging.h>

#include "apps/hvi/commands.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "par/comm.hpp"

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'locate'?)" for a name within a third of its length of one command.
std::string nearest_hint(const std::string& typed, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const auto& n : names)
    if (const std::size_t d = edit_distance(typed, n); d < best_distance)
      best = n, best_distance = d;
  if (best.empty() || best_distance > std::max<std::size_t>(2, best.size() / 3)) return {};
  return " (did you mean '" + best + "'?)";
}

// One line on stderr and the exit code. In an MPI run every rank holds the same state, so an
// error of the inputs or the numerics is every rank's (rank 0 says it); any other may be one
// rank's alone, which says it, and the run ends on every rank, as the others may be waiting
// for it in a collective.
int fail(const hvi::par::Comm& world, int code, const std::string& message, bool every_rank) {
  if (world.rank() == 0 || !every_rank)
    fmt::print(stderr, "{}{}\n", world.serial() ? "" : fmt::format("[rank {}] ", world.rank()),
               message);
  if (world.serial()) return code;
  std::fflush(stderr);
  world.abort(code);
}

}  // namespace

int main(int argc, char** argv) {
  // MPI only when mpirun started us (par/comm.hpp); otherwise one rank and no MPI at all.
  hvi::par::Session mpi(argc, argv);
  const hvi::par::Comm world = mpi.world();
  // Past a file-size limit (ulimit -f) the kernel would kill us with SIGXFSZ
  // mid-write; ignored, the write fails with EFBIG and is reported like a full
  // disk: one line, exit 1, no file left under its final name.
  std::signal(SIGXFSZ, SIG_IGN);
  // Ceres reports through glog; the command reports its own errors and
  // warnings in one line each, so glog stays quiet below FATAL.
  FLAGS_minloglevel = google::GLOG_FATAL;
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  CLI::App app{"hvi: hypervelocity impact simulation, wave analysis and impact location"};
  app.set_version_flag("--version", std::string("hvi ") + hvi::build_version());
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, hvi::app::Runner>> commands;
  auto add = [&](auto make) {
    const auto before = app.get_subcommands({}).size();
    auto runner = make(app);
    commands.emplace_back(app.get_subcommands({}).at(before), std::move(runner));
  };
  add(hvi::app::add_dispersion);
  add(hvi::app::add_pick);
  add(hvi::app::add_analyze);
  add(hvi::app::add_locate);
  add([&](CLI::App& a) { return hvi::app::add_simulate(a, world); });
  add([&](CLI::App& a) { return hvi::app::add_run(a, world); });
  add(hvi::app::add_convert);
  add(hvi::app::add_events);
  add(hvi::app::add_materials);
  add([&](CLI::App& a) { return hvi::app::add_study(a, world); });
  // User materials, beside the built-in ones: `hvi --materials DIR ...` or
  // `hvi <command> ... --materials DIR` (fallthrough), repeatable.
  std::vector<std::string> material_dirs;
  app.add_option("--materials", material_dirs,
                 "a directory of user material files NAME.toml, searched before the built-in "
                 "data/materials (also $HVI_MATERIALS_PATH, colon-separated)");
  app.fallthrough();
  for (auto* sub : app.get_subcommands({})) sub->fallthrough();
  // An empty value ("--region ''") would read as "not given": refuse it.
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) continue;
    const auto eq = arg.find('=');
    if ((eq != std::string::npos && eq + 1 == arg.size()) ||
        (eq == std::string::npos && i + 1 < argc && argv[i + 1][0] == '\0')) {
      fmt::print(stderr, "hvi: error: {}: an empty value\n", arg.substr(0, eq));
      return 2;
    }
  }
  // An unknown command or a typo: name it and the nearest command.
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (auto* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      fmt::print(stderr, "hvi: error: unknown command '{}'{}; the commands are {}\n", argv[1],
                 nearest_hint(argv[1], names), fmt::join(names, ", "));
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "hvi: error: {}\n", e.what());
    return 2;
  }
  try {
    if (!material_dirs.empty()) {
      std::string path;
      for (const auto& d : material_dirs) {
        std::error_code ec;
        if (!std::filesystem::is_directory(d, ec))
          throw hvi::InputError("--materials", "'" + d + "' is not a directory");
        path += (path.empty() ? "" : ":") + d;
      }
      if (const char* env = std::getenv("HVI_MATERIALS_PATH"); env && *env)
        path += ":" + std::string(env);
      ::setenv("HVI_MATERIALS_PATH", path.c_str(), 1);
    }
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
    return 1;
  } catch (const hvi::InputError& e) {
    return fail(world, 2, fmt::format("hvi: error: {}", e.what()), true);
  } catch (const hvi::NumericalError& e) {
    return fail(world, 1, fmt::format("hvi: error: {}", e.what()), true);
  } catch (const hvi::WriteError& e) {
    return fail(world, 1, fmt::format("hvi: error: {}", e.what()), false);
  } catch (const std::exception& e) {
    return fail(world, 1, fmt::format("hvi: internal error: {}", e.what()), false);
  }
}
