// hvi events: every event of an AE test. Hits (Vallen .pridb, or a .tradb's
// record triggers) are grouped into events (locate/events.hpp), each channel
// is timed from its waveform where the records are at hand (the default
// picker) or by its hit time, and each event is located. Writes
// DIR/events.csv, DIR/events.json (arrivals, warnings) and DIR/events.png.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "apps/hvi/commands.hpp"
#include "apps/hvi/inputs.hpp"
#include "apps/hvi/options.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/output_dir.hpp"
#include "locate/events.hpp"
#include "locate/locator.hpp"
#include "locate/render.hpp"
#include "vallen/vallen.hpp"

namespace hvi::app {

namespace {

struct EventsArgs {
  std::string file, sensors, tradb, speed, out;
  PickFlags pick;
  double sigma_t = 0.1e-6;
  bool force = false;
};

// Each event is one location (tens of ms, more with waveforms to pick): a
// test of more events than this runs for minutes.
constexpr std::size_t kMaxEvents = 5000;

struct Event {
  int number = 0;
  std::vector<Arrival> arrivals;
  std::vector<std::string> timed_by;  // "waveform" or "hit", per arrival
  std::size_t dropped = 0;
  double first_hit_s = 0.0;
  std::optional<locate::Summary> where;
  std::string status;
};

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

int run_events(const EventsArgs& a) {
  const bool is_tradb = has_suffix(a.file, ".tradb"), is_pridb = has_suffix(a.file, ".pridb");
  if (!is_tradb && !is_pridb)
    throw InputError(a.file, "expected a Vallen .pridb (hits) or .tradb (transient records)");
  std::string sensors_path;
  const std::vector<Sensor> sensors = sensors_for(a.sensors, a.file, "--sensors", &sensors_path);
  locate::check_sensor_span(sensors, sensors_path);  // the layout, before any event
  locate::Options opt;
  if (a.speed != "auto") {
    opt.speed_m_s = parse_number(a.speed, "--speed");
    if (!(*opt.speed_m_s >= 10.0 && *opt.speed_m_s <= 1e5))
      throw InputError("--speed", "expected a speed in m/s between 10 and 100000, or 'auto'");
  }
  opt.uncertainty.sigma_full_quality_s = a.sigma_t;
  opt.uncertainty.sigma_max_s = std::max(opt.uncertainty.sigma_max_s, a.sigma_t);
  opt.sensors_where = sensors_path;
  dsp::PickOptions po = pick_options(a.pick);

  // Hits: the .pridb given or beside the .tradb; else every record's trigger.
  std::optional<std::string> pridb = is_pridb ? std::optional(a.file) : companion(a.file, ".pridb");
  std::optional<std::string> tradb = !a.tradb.empty() ? std::optional(a.tradb)
                                     : is_tradb       ? std::optional(a.file)
                                                      : std::nullopt;
  std::vector<vallen::Hit> hits;
  if (pridb) hits = vallen::read_pridb_hits(*pridb);
  std::map<std::int64_t, vallen::TransientRecord> records;
  if (tradb) {
    vallen::RecordSelection sel;
    for (const auto& h : hits)
      if (h.trai > 0) sel.trai.insert(h.trai);
    if (pridb && sel.trai.empty())
      throw InputError(*pridb,
                       "no hit names a transient record (TRAI): nothing to pick from " + *tradb);
    std::vector<vallen::TransientRecord> list;
    try {
      list = vallen::read_tradb(*tradb, sel);
    } catch (const InputError& e) {
      const std::string what = e.what();
      if (what.find("no transient record with TRAI") == std::string::npos) throw;
      throw InputError(pridb ? *pridb : *tradb, "a hit has no record in " + *tradb + " (" +
                                                    what.substr(what.rfind("TRAI")) + ")");
    }
    for (auto& r : list) records.emplace(r.trai, std::move(r));
    if (!pridb)
      for (const auto& [trai, r] : records) hits.push_back({0, r.time_s, r.chan, trai, {}, {}});
  }

  std::map<std::string, const Sensor*> sensor_of;
  for (const auto& s : sensors) sensor_of[s.id] = &s;
  std::vector<locate::HitTime> times;
  std::vector<const vallen::Hit*> placed;
  std::size_t unplaced = 0;
  for (const auto& h : hits) {
    const std::string id = vallen::channel_id(h.chan);
    if (!sensor_of.count(id)) {
      ++unplaced;
      continue;
    }
    times.push_back({id, h.time_s});
    placed.push_back(&h);
  }
  if (times.empty())
    throw InputError(sensors_path, "no hit is on a channel with a sensor position (ids ch<N>)");
  const double slowest = opt.speed_m_s ? *opt.speed_m_s : opt.auto_speed_min_m_s;
  const double window = locate::max_sensor_distance_m(sensors) / slowest;
  const auto groups = locate::group_hits(times, window);
  if (!a.force && groups.size() > kMaxEvents)
    throw InputError(a.file, fmt::format("{} events, more than the {} located without --force "
                                         "(each is a location: this would run for minutes)",
                                         groups.size(), kMaxEvents));
  const std::size_t needed = opt.speed_m_s ? 3 : 4;

  std::vector<Event> events;
  for (const auto& g : groups) {
    Event e;
    e.number = static_cast<int>(events.size()) + 1;
    e.dropped = g.dropped;
    e.first_hit_s = times[g.hits.front()].time_s;
    for (const std::size_t i : g.hits) {
      const vallen::Hit& h = *placed[i];
      Arrival arr{times[i].id, h.time_s, 1.0};
      std::string by = "hit";
      if (const auto r = records.find(h.trai); r != records.end()) {
        const Record rec = vallen::to_record(r->second);
        const dsp::Pick p = dsp::pick_arrival(rec.samples, rec.t0_s, rec.dt_s, po, rec.trigger_s);
        arr.arrival_s = p.arrival_s;
        arr.quality = p.quality;
        by = "waveform";
      }
      e.arrivals.push_back(arr);
      e.timed_by.push_back(by);
    }
    const auto timed = std::count_if(e.arrivals.begin(), e.arrivals.end(),
                                     [](const Arrival& x) { return x.arrival_s.has_value(); });
    if (static_cast<std::size_t>(timed) < needed) {
      e.status = fmt::format("too few hits ({} timed, {} needed)", timed, needed);
    } else {
      try {
        opt.arrivals_where = fmt::format("{}: event {}", a.file, e.number);
        e.where = locate::locate(sensors, e.arrivals, opt);
        e.status = e.where->dof == 0 ? "exact" : "located";
        if (e.where->candidates.size() > 1) e.status = "ambiguous";
      } catch (const InputError& err) {
        e.status = std::string("not located: ") + err.what();
        std::replace(e.status.begin(), e.status.end(), ',', ';');
      }
    }
    events.push_back(std::move(e));
  }

  io::OutputDirectory out_dir(a.out, {"events.csv", "events.json", "events.png"});
  const std::filesystem::path dir(a.out);
  std::string csv =
      "event,time_s,y_m,z_m,sigma_y_m,sigma_z_m,speed_m_s,sensors_used,rms_residual_s,status\n";
  nlohmann::json list = nlohmann::json::array();
  std::vector<locate::EventMark> marks;
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); };
  for (const auto& e : events) {
    nlohmann::json j;
    j["event"] = e.number;
    j["status"] = e.status;
    j["first_hit_s"] = e.first_hit_s;
    j["repeated_hits_dropped"] = e.dropped;
    nlohmann::json arr = nlohmann::json::array();
    for (std::size_t k = 0; k < e.arrivals.size(); ++k)
      arr.push_back(
          {{"id", e.arrivals[k].id},
           {"arrival_s", e.arrivals[k].arrival_s ? nlohmann::json(*e.arrivals[k].arrival_s)
                                                 : nlohmann::json(nullptr)},
           {"quality", e.arrivals[k].quality},
           {"timed_by", e.timed_by[k]}});
    j["arrivals"] = arr;
    if (e.where) {
      const auto& s = *e.where;
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", e.number, num(s.t0_s), num(s.y_m),
                         num(s.z_m), num(s.sigma_y_m), num(s.sigma_z_m), num(s.speed_m_s),
                         join(s.sensors_used, ";"), num(s.rms_residual_s), e.status);
      j["location"] = locate::to_json(s);
      marks.push_back({e.number, &*e.where});
    } else {
      std::vector<std::string> ids;
      for (const auto& x : e.arrivals) ids.push_back(x.id);
      csv += fmt::format("{},{},,,,,,{},,{}\n", e.number, num(e.first_hit_s), join(ids, ";"),
                         e.status);
    }
    list.push_back(j);
  }
  nlohmann::json report;
  report["source_file"] = a.file;
  report["sensors_file"] = sensors_path;
  report["hits"] = hits.size();
  report["hits_without_sensor"] = unplaced;
  report["grouping_window_s"] = window;
  report["picker"] = dsp::to_string(po.method);
  report["events"] = list;
  io::write_text(dir / "events.csv", csv);
  io::write_json(dir / "events.json", report);
  locate::render_events_png(
      dir / "events.png", marks, sensors,
      fmt::format("{}: {} events, {} located", std::filesystem::path(a.file).filename().string(),
                  events.size(), marks.size()));
  out_dir.finish();
  for (const auto& e : events) {
    if (e.where)
      fmt::print("event {}: ({:.4f}, {:.4f}) m +- ({:.4f}, {:.4f}), {} sensors, {}\n", e.number,
                 e.where->y_m, e.where->z_m, e.where->sigma_y_m, e.where->sigma_z_m,
                 e.where->sensors_used.size(), e.status);
    else
      fmt::print("event {}: {}\n", e.number, e.status);
    if (e.where)
      for (const auto& w : e.where->warnings)
        fmt::print(stderr, "hvi events: event {}: warning: {}\n", e.number, w);
  }
  if (unplaced)
    fmt::print(stderr, "hvi events: warning: {} hits on channels without a sensor position\n",
               unplaced);
  fmt::print("hvi events: {} hits, {} events, {} located -> {}\n", hits.size(), events.size(),
             marks.size(), (dir / "events.csv").string());
  return 0;
}

}  // namespace

Runner add_events(CLI::App& app) {
  auto a = std::make_shared<EventsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "events",
      "Group the hits of an AE test into events, time each channel and locate every event");
  cmd->add_option("FILE", a->file, "Vallen .pridb (hits) or .tradb (transient records)")
      ->required();
  cmd->add_option("--sensors", a->sensors,
                  "sensor positions: CSV (id,y_m,z_m with ids ch<N>) or .vaex (default: the "
                  ".vaex beside FILE)");
  cmd->add_option("--tradb", a->tradb,
                  "transient records to pick the hits from (default: FILE itself when it is a "
                  ".tradb; with a .pridb alone the hit times are used)");
  cmd->add_option("--speed", a->speed, "plate speed in m/s, or 'auto' to fit it per event")
      ->required();
  cmd->add_option("--sigma-t", a->sigma_t, "arrival standard deviation of a quality-1 pick (s)")
      ->capture_default_str()
      ->check(arrival_sigma());
  add_pick_flags(cmd, a->pick);
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_flag("--force", a->force, "locate more than 5000 events");
  return [a] { return run_events(*a); };
}

}  // namespace hvi::app
