// The study behind docs/measured.md: every picker on a real record (the Vallen
// pencil-lead break, against the hardware's hit times and Vallen's location)
// and on the default scene's noise-free traces (against first contact and the
// S0 plate speed), with the time per pick. Run: build/release/tests/vallen_heavy_tests
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>

#include <fmt/core.h>

#include "core/io.hpp"
#include "dsp/pickers.hpp"
#include "dsp/records.hpp"
#include "locate/locator.hpp"
#include "vallen/vallen.hpp"

namespace hvi {
namespace {

namespace fs = std::filesystem;
using dsp::PickMethod;

constexpr PickMethod kMethods[] = {PickMethod::threshold_cfd, PickMethod::threshold_aic,
                                   PickMethod::threshold,     PickMethod::aic,
                                   PickMethod::sta_lta,       PickMethod::hinkley};

double ms_per_pick(const TraceSet& set, const dsp::PickOptions& o, std::vector<Arrival>& out) {
  const auto t = std::chrono::steady_clock::now();
  constexpr int kRepeat = 5;
  for (int r = 0; r < kRepeat; ++r) out = dsp::pick_arrivals(set, o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  return 1e3 * s / (kRepeat * static_cast<double>(set.traces.size()));
}

TEST(MeasuredHeavy, PickerTableOnRealAndSimulatedRecords) {
  const fs::path steel = fs::path(HVI_DATA_DIR) / "recordings/vallen-steel-plate";
  std::vector<Record> recs;
  for (const auto& r : vallen::read_tradb(steel / "sample.tradb"))
    recs.push_back(vallen::to_record(r));
  const TraceSet real = dsp::assemble_records(recs);
  std::map<std::string, double> hit;
  for (const auto& h : vallen::read_pridb_hits(steel / "sample.pridb"))
    hit[vallen::channel_id(h.chan)] = h.time_s;
  const auto vaex = vallen::read_vaex_sensors(steel / "sample.vaex");

  const TraceSet sim = io::read_traces(fs::path(HVI_DATA_DIR) / "traces/default-run/traces.csv");
  const auto sim_sensors =
      io::read_sensors(fs::path(HVI_DATA_DIR) / "traces/default-run/sensors.csv");
  const double contact = 0.4e-3 / 4117.0, plate = 5584.67;

  fmt::print(
      "| picker | steel plate: pick - hit, ch1 / ch2 / ch3 / ch4 (us) | location vs Vallen's (mm) "
      "| ms per pick (100k samples) | default scene: t0 - contact (us) | speed free (m/s, vs "
      "5585) |\n|---|---|---|---|---|---|\n");
  for (const PickMethod m : kMethods) {
    dsp::PickOptions o{.method = m, .screen_s0 = true};
    std::vector<Arrival> a;
    const double ms = ms_per_pick(real, o, a);
    std::string errs;
    for (const char* id : {"ch1", "ch2", "ch3", "ch4"}) {
      const auto it =
          std::find_if(a.begin(), a.end(), [&](const Arrival& x) { return x.id == id; });
      errs +=
          (errs.empty() ? "" : " / ") +
          (it != a.end() && it->arrival_s ? fmt::format("{:+.2f}", (*it->arrival_s - hit[id]) * 1e6)
                                          : std::string("dead"));
    }
    std::string where = "-";
    locate::Options lo;
    lo.speed_m_s = 5000.0;
    try {
      const auto s = locate::locate(vaex, a, lo);
      where = fmt::format("{:.1f}", std::hypot(s.y_m - 0.222, s.z_m - 0.366) * 1e3);
    } catch (const std::exception&) {
    }
    const auto sa = dsp::pick_arrivals(sim, o);
    locate::Options so;
    so.region = locate::Region{-0.2, 0.2, -0.2, 0.2};
    so.speed_m_s = plate;
    std::string t0 = "-", v = "-";
    try {
      t0 = fmt::format("{:+.2f}", (locate::locate(sim_sensors, sa, so).t0_s - contact) * 1e6);
      so.speed_m_s.reset();
      v = fmt::format("{:.0f}", locate::locate(sim_sensors, sa, so).speed_m_s);
    } catch (const std::exception&) {
    }
    fmt::print("| {} | {} | {} | {:.2f} | {} | {} |\n", dsp::to_string(m), errs, where, ms, t0, v);
  }
}

}  // namespace
}  // namespace hvi
