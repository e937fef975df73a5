// Picking and locating a real pencil-lead break (Vallen AMSY-6, steel plate,
// data/recordings/vallen-steel-plate): the records' own pre-trigger gives the
// noise; the default picker lands on the hardware's hits, the location on
// Vallen's own (0.222, 0.366) m at 5000 m/s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "dsp/pickers.hpp"
#include "dsp/records.hpp"
#include "locate/locator.hpp"
#include "vallen/vallen.hpp"

namespace hvi {
namespace {

namespace fs = std::filesystem;
const fs::path kSteel = fs::path(HVI_DATA_DIR) / "recordings/vallen-steel-plate";

TraceSet steel_plate() {
  std::vector<Record> recs;
  for (const auto& r : vallen::read_tradb(kSteel / "sample.tradb"))
    recs.push_back(vallen::to_record(r));
  return dsp::assemble_records(recs);
}

std::map<std::string, double> vallen_hits() {
  std::map<std::string, double> out;
  for (const auto& h : vallen::read_pridb_hits(kSteel / "sample.pridb"))
    out[vallen::channel_id(h.chan)] = h.time_s;
  return out;
}

TEST(MeasuredPencilLeadBreak, RecordsShareOneGridAndKeepTheirTriggers) {
  const TraceSet set = steel_plate();
  ASSERT_EQ(set.traces.size(), 4u);
  EXPECT_DOUBLE_EQ(set.dt_s, 2e-7);
  const auto hits = vallen_hits();
  for (const auto& t : set.traces) {
    ASSERT_TRUE(t.trigger_s) << t.id;
    EXPECT_NEAR(*t.trigger_s, hits.at(t.id), 1e-12);
    EXPECT_GT(*t.trigger_s - set.t0_s, 50e-6);  // every channel keeps >= 50 us of pre-trigger
  }
}

// With no flag: every channel alive (70-80 dB SNR), picked within 1 us of the
// hardware hit, and located within 3 mm of Vallen's location.
TEST(MeasuredPencilLeadBreak, DefaultPickerMatchesTheHitsAndLocation) {
  const TraceSet set = steel_plate();
  const auto hits = vallen_hits();
  const auto arrivals = dsp::pick_arrivals(set, {});
  ASSERT_EQ(arrivals.size(), 4u);
  for (const auto& a : arrivals) {
    ASSERT_TRUE(a.arrival_s) << a.id;
    std::printf("%s: pick - hit %+.2f us, quality %.2f\n", a.id.c_str(),
                (*a.arrival_s - hits.at(a.id)) * 1e6, a.quality);
    EXPECT_NEAR(*a.arrival_s, hits.at(a.id), 1e-6) << a.id;
    EXPECT_GT(a.quality, 0.8) << a.id;
  }
  locate::Options o;
  o.speed_m_s = 5000.0;
  const auto sensors = vallen::read_vaex_sensors(kSteel / "sample.vaex");
  const locate::Summary s = locate::locate(sensors, arrivals, o);
  const double err = std::hypot(s.y_m - 0.222, s.z_m - 0.366);
  std::printf("located (%.4f, %.4f) m, %.2f mm from Vallen's (0.222, 0.366)\n", s.y_m, s.z_m,
              err * 1e3);
  EXPECT_LT(err, 3e-3);
}

// The rule the pickers used before measured records (noise = first 10 % of the
// record, 1.9 ms here, which holds the whole event) calls every channel dead;
// the record's own pre-trigger must be what makes them alive.
TEST(MeasuredPencilLeadBreak, TheFirstTenthIsNotNoise) {
  const TraceSet set = steel_plate();
  dsp::PickOptions o;
  o.pre_trigger_s = 0.1 * static_cast<double>(set.samples()) * set.dt_s;
  for (const auto& t : set.traces) {
    EXPECT_FALSE(dsp::pick_arrival(t.samples, set.t0_s, set.dt_s, o).arrival_s) << t.id;
    const dsp::NoiseWindow w = dsp::noise_window(t.samples, set.t0_s, set.dt_s, {}, t.trigger_s);
    EXPECT_EQ(w.source, "trigger");
    // Without the stated trigger a quiet lead-in is found instead: at least
    // 20 us of it, ending before the hit (real noise is coloured, so a block
    // may stand out earlier; the window is then shorter, never wrong).
    const dsp::NoiseWindow lead =
        dsp::noise_window(t.samples, set.t0_s, set.dt_s, {}, std::nullopt);
    EXPECT_EQ(lead.source, "lead-in");
    EXPECT_LT(set.time(lead.noise_end), *t.trigger_s);
    EXPECT_GT(set.time(lead.noise_end), set.t0_s + 20e-6);
    const dsp::Pick p = dsp::pick_arrival(t.samples, set.t0_s, set.dt_s, {});
    const dsp::Pick q = dsp::pick_arrival(t.samples, set.t0_s, set.dt_s, {}, t.trigger_s);
    ASSERT_TRUE(p.arrival_s && q.arrival_s) << t.id;
    EXPECT_NEAR(*p.arrival_s, *q.arrival_s, 0.1e-6) << t.id;
  }
}

}  // namespace
}  // namespace hvi
