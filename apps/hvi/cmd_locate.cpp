// hvi locate: impact location from sensors and arrival times (or traces, picked
// here): delay-and-sum image (Eq. 19), Ceres refinement with error bars, sensor
// screening. Writes DIR/location.json, DIR/image.png and, from traces,
// DIR/arrivals.csv. The physics lives in locate/; this file only wires it.
#include <cmath>
#include <limits>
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
#include "core/io.hpp"
#include "core/output_dir.hpp"
#include "dsp/figures.hpp"
#include "dsp/mode_split.hpp"
#include "dsp/pickers.hpp"
#include "locate/locator.hpp"
#include "locate/option_bounds.hpp"
#include "locate/render.hpp"

namespace hvi::app {

namespace {

struct LocateArgs {
  std::string sensors, arrivals, traces, out, trai;
  PickFlags pick;
  std::string speed;
  std::string region;
  double pixel = 0.0;
  std::string fusion = "sum";
  std::string loss = "huber";
  double sigma_t = 0.1e-6;
  std::string near_field;
  bool no_screen = false;
  std::optional<double> true_y, true_z;
  int threads = 0;
  bool force = false;
};

locate::Region parse_region(const std::string& text) {
  const std::vector<double> v = parse_list(text, "--region", 4);
  const locate::Region region{v[0], v[1], v[2], v[3]};
  locate::check_region(region, {"--region", "YMIN", "YMAX", "ZMIN", "ZMAX"});
  return region;
}

}  // namespace

Runner add_locate(CLI::App& app) {
  auto a = std::make_shared<LocateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "locate", "Impact location: delay-and-sum image (Eq. 19) + Ceres refinement with error bars");
  cmd->add_option("--sensors", a->sensors,
                  "sensor positions: CSV (id,y_m,z_m), a VisualAE .vaex setup or a gauges.h5 "
                  "(default for a .tradb: the .vaex beside it)");
  auto* arr = cmd->add_option("--arrivals", a->arrivals, "arrivals CSV (id,arrival_s,quality)");
  auto* tr = cmd->add_option("--traces", a->traces,
                             "traces (.csv, .h5, gauges.h5 or a Vallen .tradb): first arrivals "
                             "are picked (S0 screened) and written to DIR/arrivals.csv");
  cmd->add_option("--trai", a->trai, "Vallen .tradb: the records to read, e.g. 1-4");
  add_pick_flags(cmd, a->pick);
  arr->excludes(tr);
  tr->excludes(arr);
  cmd->add_option("--speed", a->speed, "plate (S0) speed in m/s, or 'auto' to estimate it")
      ->required();
  cmd->add_option("--region", a->region,
                  "image region YMIN,YMAX,ZMIN,ZMAX in m (default: the sensors' bounding box "
                  "enlarged by 20% on every side)");
  cmd->add_option("--pixel", a->pixel, "pixel size in m (default: the region's longer side / 500)")
      ->check(number_in(locate::kPixelRange_m));
  cmd->add_option("--fusion", a->fusion, "sum (paper) or product (consensus)")
      ->capture_default_str();
  cmd->add_option("--sigma-t", a->sigma_t,
                  "arrival standard deviation in s of a quality-1 pick (sigma = this / quality)")
      ->capture_default_str()
      ->check(arrival_sigma());
  cmd->add_option("--loss", a->loss, "robust loss: huber, cauchy or none (scale 3 sigma)")
      ->capture_default_str();
  cmd->add_option("--near-field", a->near_field,
                  "shock-speed profile CSV (r_m,speed_m_s) for the HVI-influenced area (Eq. 18); "
                  "off by default");
  cmd->add_flag("--no-screen", a->no_screen, "do not reject outlier sensors");
  cmd->add_option("--true-y", a->true_y, "true impact y in m (drawn on the image)")
      ->check(finite_number());
  cmd->add_option("--true-z", a->true_z, "true impact z in m (drawn on the image)")
      ->check(finite_number());
  cmd->add_option("--threads", a->threads, "image threads (0: all)")
      ->capture_default_str()
      ->check(thread_count());
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_flag("--force", a->force, "locate with more than 256 sensors");

  return [a] {
    if (a->arrivals.empty() == a->traces.empty())
      throw InputError("hvi locate", "give exactly one of --arrivals or --traces");
    if (a->true_y.has_value() != a->true_z.has_value())
      throw InputError("--true-y/--true-z", "give both or neither");
    locate::Options opt;
    if (a->speed != "auto") opt.speed_m_s = parse_number(a->speed, "--speed");
    if (!a->region.empty()) opt.region = parse_region(a->region);
    if (a->pixel > 0.0) opt.pixel_m = a->pixel;
    if (a->fusion == "sum")
      opt.fusion = locate::Fusion::sum;
    else if (a->fusion == "product")
      opt.fusion = locate::Fusion::product;
    else
      throw InputError("--fusion", "expected 'sum' or 'product', got '" + a->fusion + "'");
    if (a->loss == "huber")
      opt.loss = locate::Loss::huber;
    else if (a->loss == "cauchy")
      opt.loss = locate::Loss::cauchy;
    else if (a->loss == "none")
      opt.loss = locate::Loss::none;
    else
      throw InputError("--loss", "expected huber, cauchy or none, got '" + a->loss + "'");
    opt.uncertainty.sigma_full_quality_s = a->sigma_t;
    opt.uncertainty.sigma_max_s = std::max(opt.uncertainty.sigma_max_s, a->sigma_t);
    if (!a->near_field.empty()) opt.near_field = locate::read_shock_speed_profile(a->near_field);
    opt.screening.reject_outliers = !a->no_screen;
    if (a->force) opt.max_sensors = std::numeric_limits<std::size_t>::max();
    opt.threads = a->threads;

    std::string sensors_path;
    const std::vector<Sensor> sensors =
        sensors_for(a->sensors, a->traces, "--sensors", &sensors_path);
    opt.sensors_where = sensors_path;
    dsp::PickOptions po = pick_options(a->pick);
    po.screen_s0 = true;
    std::vector<Arrival> arrivals;
    std::optional<TraceSet> traces;
    if (!a->traces.empty()) {
      traces = load_traces(a->traces, a->trai);
      io::check_traces_match_sensors(*traces, sensors, a->traces);
      arrivals = dsp::pick_arrivals(*traces, po);
      opt.arrivals_where = a->traces + " (picked)";
    } else {
      arrivals = io::read_arrivals(a->arrivals);
      opt.arrivals_where = a->arrivals;
    }
    const locate::Summary s = locate::locate(sensors, arrivals, opt);

    io::OutputDirectory out_dir(a->out,
                                {"location.json", "image.png", "arrivals.csv", "waveforms.png"});
    const std::filesystem::path dir(a->out);
    if (!a->traces.empty()) io::write_arrivals(dir / "arrivals.csv", arrivals);
    nlohmann::json j = locate::to_json(s);
    if (a->true_y) {
      j["true_point"] = {{"y_m", *a->true_y}, {"z_m", *a->true_z}};
      j["error_m"] = std::hypot(s.y_m - *a->true_y, s.z_m - *a->true_z);
    }
    locate::RenderOptions ro;
    ro.true_y_m = a->true_y;
    ro.true_z_m = a->true_z;
    locate::render_png(dir / "image.png", s, sensors, ro);
    if (traces) {
      // The record section of what was picked, at the distances from the located
      // point, with the located speed's line from the fitted origin time.
      const TraceSet picked = dsp::first_arrival_channels(*traces);
      std::vector<dsp::SectionTrace> section;
      for (const Trace& t : picked.traces) {
        dsp::SectionTrace st{t.id, &t.samples, std::nullopt, std::nullopt};
        for (const Sensor& sn : sensors)
          if (sn.id == t.id) st.distance_m = std::hypot(sn.y_m - s.y_m, sn.z_m - s.z_m);
        for (const Arrival& ar : arrivals)
          if (ar.id == t.id) st.pick_s = ar.arrival_s;
        section.push_back(std::move(st));
      }
      dsp::SectionOptions so;
      so.title = "record section: " + std::filesystem::path(a->traces).filename().string() +
                 ", distances from the located point";
      so.unit = sample_unit(a->traces);
      so.origin_s = s.t0_s;
      so.lines.push_back({"located speed", s.speed_m_s});
      dsp::save_record_section_png(dir / "waveforms.png", picked.t0_s, picked.dt_s, section, so);
      j["images"] = {{"location", "image.png"}, {"waveforms", "waveforms.png"}};
    } else {
      j["images"] = {{"location", "image.png"}};
    }
    io::write_json(dir / "location.json", j);
    out_dir.finish();
    for (const auto& w : s.warnings) fmt::print(stderr, "hvi locate: warning: {}\n", w);
    fmt::print(
        "hvi locate: y = {:.3f} mm +- {:.3f}, z = {:.3f} mm +- {:.3f}, v = {:.0f} m/s, "
        "rms residual {:.3g} us, {} used, {} rejected -> {}\n",
        s.y_m * 1e3, s.sigma_y_m * 1e3, s.z_m * 1e3, s.sigma_z_m * 1e3, s.speed_m_s,
        s.rms_residual_s * 1e6, s.sensors_used.size(), s.sensors_rejected.size(), a->out);
    return 0;
  };
}

}  // namespace hvi::app
