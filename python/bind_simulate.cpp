// hvi.simulate(scene): a scene deck given as a dict (the keys of a TOML deck,
// e.g. tomllib.load of data/scenes/default.toml, edited) or as a deck's path.
// The dict becomes a toml::table and goes through the scene loader itself (via a
// temporary deck), so its checks and messages are those of `hvi simulate`
// ("scene: <key>: <what>" instead of "<file>:<line>: <key>: <what>").
//
// The run releases the GIL. Called from the main thread, SIGINT (Ctrl-C) and
// SIGTERM stop it cleanly at the next step, as in the command: the partial
// run is discarded and KeyboardInterrupt raised (SIGTERM: the signal is
// delivered again once Python's handlers are back).
#include <unistd.h>

#include <cctype>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/output_dir.hpp"
#include "python/convert.hpp"
#include "sim/scene.hpp"
#include "sim/simulate.hpp"
#include "sim/work.hpp"

namespace hvi::python {

namespace {

namespace fs = std::filesystem;

std::string type_name(py::handle v) {
  return py::str(v.get_type().attr("__name__"));
}

void to_toml(py::handle value, const std::string& key, toml::array& out);
toml::table to_table(py::handle mapping, const std::string& key);

// A scalar, list or dict as the TOML node toml++ would have parsed.
template <class Insert>
void convert(py::handle value, const std::string& key, Insert&& insert) {
  py::object v = py::reinterpret_borrow<py::object>(value);
  py::module_ np = py::module_::import("numpy");
  if (py::isinstance(v, np.attr("generic"))) v = v.attr("item")();  // numpy scalars
  if (py::isinstance(v, np.attr("ndarray"))) v = v.attr("tolist")();
  if (py::isinstance<py::bool_>(v)) {
    insert(toml::value<bool>(v.cast<bool>()));
  } else if (py::isinstance<py::int_>(v)) {
    long long i = 0;
    try {
      i = v.cast<long long>();
    } catch (const py::cast_error&) {
      throw InputError("scene", key + ": the integer does not fit in 64 bits");
    }
    insert(toml::value<std::int64_t>(static_cast<std::int64_t>(i)));
  } else if (py::isinstance<py::float_>(v)) {
    insert(toml::value<double>(v.cast<double>()));
  } else if (py::isinstance<py::str>(v)) {
    insert(toml::value<std::string>(v.cast<std::string>()));
  } else if (py::isinstance(v, py::module_::import("collections.abc").attr("Mapping"))) {
    insert(to_table(v, key));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array a;
    for (py::handle item : v) to_toml(item, key, a);
    insert(std::move(a));
  } else {
    throw InputError("scene", key + ": a " + type_name(v) +
                                  " is not a TOML value (number, bool, string, list or dict)");
  }
}

void to_toml(py::handle value, const std::string& key, toml::array& out) {
  convert(value, key, [&](auto&& node) { out.push_back(std::move(node)); });
}

toml::table to_table(py::handle mapping, const std::string& key) {
  toml::table t;
  for (py::handle k : mapping) {
    if (!py::isinstance<py::str>(k))
      throw InputError(
          "scene", (key.empty() ? "" : key + ": ") + "keys must be strings, got a " + type_name(k));
    const std::string name = k.cast<std::string>();
    const std::string full = key.empty() ? name : key + "." + name;
    convert(mapping[k], full, [&](auto&& node) { t.insert_or_assign(name, std::move(node)); });
  }
  return t;
}

// A private directory for the generated deck, removed when done.
class TempDeck {
 public:
  explicit TempDeck(const toml::table& table) {
    std::string dir = (fs::temp_directory_path() / "hvi-scene-XXXXXX").string();
    if (!::mkdtemp(dir.data())) throw WriteError("simulate: cannot create a temporary directory");
    dir_ = dir;
    file_ = dir_ / "scene.toml";
    std::ofstream out(file_);
    out << table << "\n";
    out.close();
    if (!out) throw WriteError("simulate: cannot write " + file_.string());
  }
  ~TempDeck() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  TempDeck(const TempDeck&) = delete;
  TempDeck& operator=(const TempDeck&) = delete;
  const fs::path& file() const { return file_; }

 private:
  fs::path dir_, file_;
};

// "<deck>[:<line>]: <what>" -> "scene: <what>": the deck and its lines are ours.
std::string rename_where(const std::string& message, const std::string& deck) {
  if (message.rfind(deck, 0) != 0) return message;
  std::size_t k = deck.size();
  if (k < message.size() && message[k] == ':') {
    std::size_t d = k + 1;
    while (d < message.size() && std::isdigit(static_cast<unsigned char>(message[d]))) ++d;
    if (d > k + 1) k = d;
  }
  if (message.compare(k, 2, ": ") == 0) k += 2;
  return "scene: " + message.substr(k);
}

sim::Scene load(py::handle scene, const std::vector<std::string>& overrides, std::string& where) {
  if (py::isinstance(scene, py::module_::import("collections.abc").attr("Mapping"))) {
    const toml::table table = to_table(scene, "");
    TempDeck deck(table);
    where = "scene";
    try {
      sim::Scene s = sim::load_scene(deck.file(), overrides);
      s.file.clear();
      return s;
    } catch (const InputError& e) {
      throw InputError("", rename_where(e.what(), deck.file().string()));
    }
  }
  where = path_of(scene, "scene");
  return sim::load_scene(where, overrides);
}

// SIGINT and SIGTERM handlers as they were (Python's), restored when destroyed.
struct SavedSignals {
  explicit SavedSignals(bool save) : active(save) {
    if (!active) return;
    sigaction(SIGINT, nullptr, &old_int);
    sigaction(SIGTERM, nullptr, &old_term);
  }
  ~SavedSignals() {
    if (!active) return;
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
  SavedSignals(const SavedSignals&) = delete;
  SavedSignals& operator=(const SavedSignals&) = delete;
  bool active = false;
  struct sigaction old_int {
  }, old_term{};
};

bool in_main_thread() {
  py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

py::dict history(const sim::FaceStrain& f) {
  py::dict d;
  d["eps_yy"] = to_numpy(f.eps_yy);
  d["eps_zz"] = to_numpy(f.eps_zz);
  d["eps_yz"] = to_numpy(f.eps_yz);
  d["eps_path"] = to_numpy(f.eps_path);
  return d;
}

py::dict run_simulate(py::handle scene, const std::vector<std::string>& overrides, int threads,
                      bool force, py::handle out_dir, bool progress) {
  if (threads < 0 || threads > 1024)
    throw InputError("threads", fmt::format("expected 0..1024 (0: all cores), got {}", threads));
  std::string where;
  const sim::Scene s = load(scene, overrides, where);
  if (!force) sim::check_work(s, where);
  std::optional<io::OutputDirectory> dir;
  sim::SimulateOptions options;
  if (!out_dir.is_none()) {
    options.out_dir = path_of(out_dir, "out_dir");
    dir.emplace(options.out_dir, std::initializer_list<const char*>{"summary.json", "gauges.h5",
                                                                    "traces.csv", "sensors.csv"});
  }
  options.progress = progress;
  options.threads = threads;

  sim::SimulationSummary r;
  int stopped_by = 0;
  {
    // Destroyed in reverse: the GIL comes back, the guard sets the default
    // actions, then Python's own handlers are restored.
    SavedSignals saved(in_main_thread());
    std::optional<sim::InterruptGuard> interrupt;
    if (saved.active) {
      interrupt.emplace();
      options.stop = interrupt->flag();
    }
    py::gil_scoped_release release;
    r = sim::simulate(s, options);
    if (interrupt) stopped_by = interrupt->exit_code() - 128;
  }
  if (dir) dir->finish();
  if (r.interrupted) {
    if (stopped_by == SIGTERM) std::raise(SIGTERM);
    PyErr_SetString(PyExc_KeyboardInterrupt,
                    fmt::format("hvi.simulate interrupted at t = {:.4g} s", r.end_time_s).c_str());
    throw py::error_already_set();
  }

  py::dict out;
  out["summary"] = to_python(r.to_json());
  out["time_s"] = to_numpy(r.time_s);
  py::dict traces;
  for (const auto& t : r.traces.traces) traces[py::str(t.id)] = to_numpy(t.samples);
  out["traces"] = traces;
  out["trace_set"] = py::cast(std::move(r.traces));
  std::vector<Sensor> covered;
  py::dict sensors;
  for (const auto& h : r.sensors) {
    if (h.source == "none") continue;
    covered.push_back({h.id, h.y_m, h.z_m});
    py::dict d;
    d["y_m"] = h.y_m;
    d["z_m"] = h.z_m;
    d["source"] = h.source;
    d["top"] = history(h.top);
    d["bottom"] = history(h.bottom);
    sensors[py::str(h.id)] = d;
  }
  out["sensors"] = sensors_dict(covered);
  out["strains"] = sensors;
  py::dict probes;
  for (const auto& p : r.probes) {
    py::dict d;
    d["x_m"] = p.x_m;
    d["y_m"] = p.y_m;
    d["z_m"] = p.z_m;
    d["source"] = p.source;
    d["pressure_pa"] = to_numpy(p.pressure_pa);
    d["density_kg_m3"] = to_numpy(p.density_kg_m3);
    d["vx_m_s"] = to_numpy(p.vx_m_s);
    d["vy_m_s"] = to_numpy(p.vy_m_s);
    d["vz_m_s"] = to_numpy(p.vz_m_s);
    std::vector<double> stress;
    for (const auto& row : p.stress_pa) stress.insert(stress.end(), row.begin(), row.end());
    d["stress_pa"] = to_numpy(std::move(stress), p.stress_pa.size(), 6);
    probes[py::str(p.id)] = d;
  }
  out["probes"] = probes;
  return out;
}

}  // namespace

void init_simulate(py::module_& m) {
  m.def("_simulate", &run_simulate, py::arg("scene"), py::arg("overrides"), py::arg("threads"),
        py::arg("force"), py::arg("out_dir"), py::arg("progress"));
  m.def(
      "scene_toml",
      [](py::handle scene) {
        std::ostringstream s;
        s << to_table(scene, "") << "\n";
        return s.str();
      },
      py::arg("scene"), "The TOML deck simulate() writes for a scene dict (for inspection).");
}

}  // namespace hvi::python
