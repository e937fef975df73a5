#include "study/study.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <thread>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "sim/scene.hpp"
#include "sim/work.hpp"
#include "study/plot.hpp"

extern char** environ;

namespace hvi::study {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::optional<nlohmann::json> read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

// The numbers of a child's summary.json, and its counts, into the row.
void read_summary(Row& row, const nlohmann::json& s) {
  for (const auto& [key, value] : s.items())
    if (value.is_number() && std::isfinite(value.get<double>()))
      row.metrics[key] = value.get<double>();
  // Each gauge's numbers as gauges.<id>.<key> (e.g. gauges.g8.arrival_s), and the location's.
  if (const auto g = s.find("gauges"); g != s.end() && g->is_array())
    for (const auto& gauge : *g) {
      if (!gauge.is_object() || !gauge.contains("id") || !gauge["id"].is_string()) continue;
      for (const auto& [key, value] : gauge.items())
        if (value.is_number() && std::isfinite(value.get<double>()))
          row.metrics["gauges." + gauge["id"].get<std::string>() + "." + key] = value.get<double>();
    }
  if (const auto l = s.find("location"); l != s.end() && l->is_object())
    for (const auto& [key, value] : l->items())
      if (value.is_number() && std::isfinite(value.get<double>()))
        row.metrics["location." + key] = value.get<double>();
  auto num = [&](const char* key) {
    const auto it = row.metrics.find(key);
    return it == row.metrics.end() ? 0.0 : it->second;
  };
  row.particles = num("particles");
  row.elements = num("elements");
  row.steps = num("steps");
}

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line.find_first_not_of(" \r") != std::string::npos) last = line;
  for (char& c : last)
    if (c == ',' || c == '"' || c == '\r') c = ' ';
  return last.substr(0, 200);
}

struct Child {
  pid_t pid = -1;
  std::size_t row = 0;
  Clock::time_point start;
  double prior_cpu_s = 0.0, prior_wall_s = 0.0;  // of the part run before a resume
};

// The settings a run directory's variant.json records.
std::vector<std::pair<std::string, std::string>> settings_of(const nlohmann::json& marker) {
  std::vector<std::pair<std::string, std::string>> out;
  if (const auto it = marker.find("settings"); it != marker.end() && it->is_object())
    for (const auto& [k, v] : it->items())
      if (v.is_string()) out.emplace_back(k, v.get<std::string>());
  std::sort(out.begin(), out.end());
  return out;
}

// An interrupted variant of these settings with its checkpoint: the child goes on from it.
// Returns the CPU and wall time of the part already run.
std::optional<std::pair<double, double>> resumable(const fs::path& dir, const Variant& v) try {
  const auto marker = read_json(dir / "variant.json");
  std::error_code ec;
  if (!marker || !marker->is_object() || marker->value("status", "") != "interrupted" ||
      !fs::is_regular_file(dir / "checkpoint.h5", ec))
    return std::nullopt;
  auto settings = v.settings;
  std::sort(settings.begin(), settings.end());
  if (settings_of(*marker) != settings) return std::nullopt;
  return std::pair{marker->value("cpu_s", 0.0), marker->value("wall_s", 0.0)};
} catch (const nlohmann::json::exception&) {
  return std::nullopt;
}

// The environment less MPI's: a child launched from a rank of an mpirun job would take the
// rank's place in it (par::Session starts MPI when it sees these variables).
std::vector<char*> child_environment() {
  std::vector<char*> env;
  for (char** e = environ; *e; ++e) {
    const std::string_view v(*e);
    if (v.starts_with("OMPI_") || v.starts_with("PMIX_") || v.starts_with("PMI_")) continue;
    env.push_back(*e);
  }
  env.push_back(nullptr);
  return env;
}

// The ranks' shares: the variants by estimated work, largest first, each to the rank with the
// least work so far (ties: the lowest rank). Every rank computes the same deal.
std::vector<int> deal(const std::vector<std::size_t>& todo, const std::vector<double>& weight,
                      int ranks) {
  std::vector<std::size_t> order(todo.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return weight[todo[a]] > weight[todo[b]]; });
  std::vector<double> load(static_cast<std::size_t>(ranks), 0.0);
  std::vector<int> owner(todo.size(), 0);
  for (std::size_t k : order) {
    const auto r =
        static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    owner[k] = static_cast<int>(r);
    load[r] += weight[todo[k]];
  }
  return owner;
}

// A variant another rank ran: its row from its run directory (done, or the status its
// variant.json records).
Row row_from_disk(const fs::path& dir, Row row) {
  if (auto done = read_variant(dir)) {
    done->settings = row.settings;
    return *done;
  }
  if (const auto marker = read_json(dir / "variant.json"); marker && marker->is_object()) {
    row.status = marker->value("status", row.status);
    row.cpu_s = marker->value("cpu_s", 0.0);
    row.wall_s = marker->value("wall_s", 0.0);
  }
  return row;
}

pid_t spawn(const Options& o, const Variant& v, const fs::path& dir, int threads, bool resume) {
  std::vector<std::string> args{o.exe.string(), o.simulate_only ? "simulate" : "run",
                                o.scene.string()};
  std::vector<std::string> sets = o.overrides;
  for (const auto& s : v.overrides()) sets.push_back(s);
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--out", dir.string(), "--quiet", "--threads", std::to_string(threads)});
  if (!o.simulate_only) args.emplace_back("--no-scalograms");
  if (o.force) args.emplace_back("--force");
  if (resume) args.insert(args.end(), {"--restart", (dir / "checkpoint.h5").string()});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = (dir / "log.txt").string();
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  // The child gets its own process group: a terminal's ^C reaches the study only, which
  // forwards it (so the study, not the shell, decides what is left half-done).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = -1;
  std::vector<char*> env = child_environment();
  const int rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0)
    throw std::runtime_error(fmt::format("cannot start {}: {}", args[0], std::strerror(rc)));
  return pid;
}

void write_marker(const fs::path& dir, const Row& row) {
  nlohmann::json j{
      {"variant", row.id}, {"status", row.status}, {"cpu_s", row.cpu_s}, {"wall_s", row.wall_s}};
  for (const auto& [k, v] : row.settings) j["settings"][k] = v;
  io::write_json(dir / "variant.json", j);
}

}  // namespace

std::optional<Row> read_variant(const fs::path& dir) try {
  const auto marker = read_json(dir / "variant.json");
  if (!marker || !marker->is_object() || marker->value("status", "") != "done") return std::nullopt;
  const auto summary = read_json(dir / "summary.json");
  if (!summary || !summary->is_object() || summary->value("interrupted", true)) return std::nullopt;
  Row row;
  row.id = dir.filename().string();
  row.settings = settings_of(*marker);
  read_summary(row, *summary);
  row.cpu_s = marker->value("cpu_s", 0.0);
  row.wall_s = marker->value("wall_s", 0.0);
  row.status = "done";
  return row;
} catch (const nlohmann::json::exception&) {
  return std::nullopt;  // a marker or summary of the wrong shape: run the variant again
}

std::string metric_key(const std::string& metric) {
  if (metric == "hole") return "hole_diameter_m";
  return metric;
}

void write_table(const fs::path& path, const std::vector<Row>& rows,
                 const std::vector<Vary>& varies, const std::string& metric) {
  std::vector<std::string> metrics = kMetricColumns;
  if (std::find(metrics.begin(), metrics.end(), metric) == metrics.end()) metrics.push_back(metric);
  std::ostringstream s;
  s << "variant";
  for (const auto& v : varies) s << ',' << v.key;
  for (const auto& m : metrics) s << ',' << m;
  s << ",cpu_s,wall_s,particles,elements,steps,status\n";
  for (const auto& r : rows) {
    s << r.id;
    for (const auto& kv : r.settings) s << ',' << kv.second;
    for (const auto& m : metrics) {
      s << ',';
      const auto it = r.metrics.find(m);
      if (r.done() && it != r.metrics.end()) s << fmt::format("{:.9g}", it->second);
    }
    if (r.done())
      s << fmt::format(",{:.3f},{:.3f},{:.0f},{:.0f},{:.0f}", r.cpu_s, r.wall_s, r.particles,
                       r.elements, r.steps);
    else
      s << ",,,,,";
    s << ',' << r.status << '\n';
  }
  io::write_text(path, s.str());
}

void write_report(const fs::path& out, const Summary& sum, const std::string& metric) {
  nlohmann::json j;
  j["metric"] = metric;
  j["resolution_key"] = sum.convergence.key;
  j["variants"] = sum.rows.size();
  j["interrupted"] = sum.interrupted;
  j["groups"] = nlohmann::json::array();
  for (const auto& g : sum.convergence.groups) {
    nlohmann::json jg{{"fixed", nlohmann::json::object()}, {"converging", g.converging}};
    for (const auto& [k, v] : g.fixed) jg["fixed"][k] = v;
    jg["spacings"] = g.h;
    if (g.order) jg["order"] = *g.order;
    if (g.reference) jg["reference"] = *g.reference;
    if (!g.note.empty()) jg["note"] = g.note;
    j["groups"].push_back(jg);
  }
  j["pareto"] = nlohmann::json::array();
  for (std::size_t i : sum.pareto) j["pareto"].push_back(sum.rows[i].id);
  io::write_json(out / "study.json", j);
  render_png(out / "study.png", sum.rows, metric, sum.convergence, sum.pareto);
}

Summary run_study(const Options& o) {
  const std::string metric = metric_key(o.metric);
  if (o.simulate_only && metric == "error_m")
    throw InputError("--metric", "error_m needs the location: drop --simulate-only");
  const auto variants = expand(o.varies);
  // Every variant's scene is checked before the first run. Its estimated work weighs it in the
  // progress line, at the rates work.hpp's bounds were sized with (particle- and element-steps
  // per second of the default scene), since the variants of a study differ a hundredfold.
  std::vector<double> weight;
  for (const auto& v : variants) {
    std::vector<std::string> sets = o.overrides;
    for (const auto& s : v.overrides()) sets.push_back(s);
    sim::Scene scene;
    try {
      scene = sim::load_scene(o.scene, sets);
    } catch (const InputError& e) {
      std::string settings;
      for (const auto& s : v.overrides()) settings += (settings.empty() ? "" : " ") + s;
      throw InputError(fmt::format("--vary (variant {}: {})", v.id, settings), e.what());
    }
    if (!o.force) sim::check_work(scene, o.scene.string() + " (variant " + v.id + ")");
    const sim::WorkEstimate w = sim::estimate_work(scene);
    weight.push_back(w.particle_steps() / 3.3e5 + w.element_steps() / 5.9e6 + 1.0);
  }
  const par::Comm& comm = o.comm;
  const bool lead = comm.rank() == 0;
  if (lead) {
    io::ensure_directory(o.out);
    io::ensure_directory(o.out / "runs");
  }
  comm.barrier();

  Summary sum;
  for (const auto& v : variants) {
    Row r;
    r.id = v.id;
    r.settings = v.settings;
    auto same = [](auto a, auto b) {
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      return a == b;
    };
    if (auto old = read_variant(o.out / "runs" / v.id); old && same(old->settings, v.settings)) {
      old->settings = v.settings;
      r = std::move(*old);
      ++sum.reused;
    }
    sum.rows.push_back(std::move(r));
  }
  const std::string table = (o.out / "study.csv").string();
  if (lead) write_table(table, sum.rows, o.varies, metric);

  // The ranks on this machine share its cores.
  int local_ranks = 1;
  if (const char* n = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE"); n && !comm.serial())
    local_ranks = std::max(1, std::atoi(n));
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, o.jobs);
  const int threads = o.threads > 0 ? o.threads : std::max(1, cores / (jobs * local_ranks));
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < sum.rows.size(); ++i)
    if (!sum.rows[i].done()) queue.push_back(i);
  std::vector<std::size_t> others;  // the variants other ranks run
  if (!comm.serial()) {
    const auto owner = deal(queue, weight, comm.size());
    std::vector<std::size_t> mine;
    for (std::size_t k = 0; k < queue.size(); ++k)
      (owner[k] == comm.rank() ? mine : others).push_back(queue[k]);
    queue = std::move(mine);
  }
  const std::size_t todo = queue.size();
  double work_total = 0.0, work_done = 0.0;
  for (std::size_t i : queue) work_total += weight[i];
  std::reverse(queue.begin(), queue.end());
  std::vector<Child> running;
  Progress progress("study", o.progress && todo > 0);
  std::size_t finished = 0;
  bool stopping = false;
  while (!queue.empty() || !running.empty()) {
    if (o.stop && o.stop->load() && !stopping) {
      stopping = true;
      for (const auto& c : running) ::kill(c.pid, SIGINT);
      queue.clear();
    }
    while (!stopping && !queue.empty() && static_cast<int>(running.size()) < jobs) {
      const std::size_t i = queue.back();
      queue.pop_back();
      const fs::path dir = o.out / "runs" / sum.rows[i].id;
      io::ensure_directory(dir);
      const auto prior = resumable(dir, variants[i]);
      std::error_code ec;
      fs::remove(dir / "variant.json", ec);
      running.push_back({spawn(o, variants[i], dir, threads, prior.has_value()), i, Clock::now(),
                         prior ? prior->first : 0.0, prior ? prior->second : 0.0});
      sum.rows[i].status = "running";
    }
    int status = 0;
    rusage ru{};
    const pid_t pid = ::wait4(-1, &status, WNOHANG, &ru);
    if (pid <= 0) {
      if (pid < 0 && errno != EINTR && errno != ECHILD)
        throw std::runtime_error(fmt::format("wait for a variant: {}", std::strerror(errno)));
      const double partial = work_total > 0 ? work_done / work_total : 1.0;
      progress.update(partial, fmt::format("{}/{} variants", finished, todo));
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    const auto c =
        std::find_if(running.begin(), running.end(), [&](const Child& x) { return x.pid == pid; });
    if (c == running.end()) continue;
    const std::size_t c_row = c->row;
    Row& row = sum.rows[c_row];
    const fs::path dir = o.out / "runs" / row.id;
    row.wall_s = c->prior_wall_s + std::chrono::duration<double>(Clock::now() - c->start).count();
    row.cpu_s = c->prior_cpu_s + static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    running.erase(c);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const auto summary = read_json(dir / "summary.json");
    if (code == 0 && summary && !summary->value("interrupted", false)) {
      read_summary(row, *summary);
      row.status = "done";
      ++sum.ran;
    } else if (code == 130 || code == 143 || stopping) {
      row.status = "interrupted";
    } else {
      row.status = fmt::format("failed (exit {}): {}", code, last_line(dir / "log.txt"));
      ++sum.failed;
    }
    write_marker(dir, row);
    ++finished;
    work_done += weight[c_row];
    if (lead) write_table(table, sum.rows, o.varies, metric);
  }
  progress.finish();
  if (!comm.serial()) {
    // Every rank's variants are on disk once all are past here.
    comm.barrier();
    for (std::size_t i : others)
      sum.rows[i] = row_from_disk(o.out / "runs" / sum.rows[i].id, sum.rows[i]);
    sum.ran = static_cast<std::size_t>(comm.sum(static_cast<double>(sum.ran)));
    sum.failed = static_cast<std::size_t>(comm.sum(static_cast<double>(sum.failed)));
    sum.interrupted = comm.bit_or(stopping ? 1u : 0u) != 0u;
    stopping = sum.interrupted;
  }
  for (auto& r : sum.rows)
    if (r.status == "running") r.status = "interrupted";
  sum.interrupted = stopping;
  sum.convergence = converge(sum.rows, metric, resolution_key(sum.rows));
  std::vector<double> cpu, value;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < sum.rows.size(); ++i)
    if (const auto d = deviation(sum.rows, i, metric, sum.convergence); d && sum.rows[i].done())
      cpu.push_back(sum.rows[i].cpu_s), value.push_back(*d), index.push_back(i);
  for (std::size_t k : pareto_front(cpu, value)) sum.pareto.push_back(index[k]);
  if (lead) {
    write_table(table, sum.rows, o.varies, metric);
    write_report(o.out, sum, metric);
  }
  return sum;
}

}  // namespace hvi::study
