// hvi: from a hypervelocity impact (simulated or measured) to a located spot.
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>
#include <glog/logging.h>

#include "apps/hvi/commands.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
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
  app.set_version_flag("--version", std::string("hvi ") + HVI_VERSION);
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, hvi::app::Runner>> commands;
  auto add = [&](hvi::app::Runner (*make)(CLI::App&)) {
    const auto before = app.get_subcommands({}).size();
    auto runner = make(app);
    commands.emplace_back(app.get_subcommands({}).at(before), std::move(runner));
  };
  add(hvi::app::add_dispersion);
  add(hvi::app::add_pick);
  add(hvi::app::add_analyze);
  add(hvi::app::add_locate);
  add(hvi::app::add_simulate);
  add(hvi::app::add_run);
  add(hvi::app::add_convert);
  add(hvi::app::add_events);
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
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
    return 1;
  } catch (const hvi::InputError& e) {
    fmt::print(stderr, "hvi: error: {}\n", e.what());
    return 2;
  } catch (const hvi::WriteError& e) {
    fmt::print(stderr, "hvi: error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "hvi: internal error: {}\n", e.what());
    return 1;
  }
}
