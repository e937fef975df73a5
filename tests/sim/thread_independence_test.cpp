// A run's outputs do not depend on its thread count, bit for bit: the SPH gathers per
// particle, the FE sums each node's forces in one order, and the energy sums (FE update, the
// SPH energy floor) add fixed blocks in index order. This is also what makes `mpirun -np N`
// with any --threads give one rank's bits (docs/mpi.md).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scene.hpp"
#include "sim/simulate.hpp"
#include "tests/summary_without_timing.hpp"

namespace hvi::sim {
namespace {

SimulationSummary run_on(const std::string& scene_name, const std::vector<std::string>& sets,
                         int threads) {
  const Scene scene =
      load_scene(std::string(HVI_DATA_DIR) + "/scenes/" + scene_name + ".toml", sets);
  SimulateOptions o;
  o.progress = false;
  o.threads = threads;
  return simulate(scene, o);
}

void expect_same_bits(const SimulationSummary& one, const SimulationSummary& three) {
  EXPECT_GT(one.energy_error, 0.0);
  EXPECT_EQ(one.energy_error, three.energy_error);
  EXPECT_EQ(one.energy_floor_j, three.energy_floor_j);
  EXPECT_EQ(one.energy_floor_events, three.energy_floor_events);
  ASSERT_EQ(one.traces.traces.size(), three.traces.traces.size());
  for (std::size_t k = 0; k < one.traces.traces.size(); ++k)
    EXPECT_EQ(one.traces.traces[k].samples, three.traces.traces[k].samples) << k;
  auto j1 = test::summary_without_timing(one.to_json());
  auto j3 = test::summary_without_timing(three.to_json());
  j1.erase("threads"), j3.erase("threads");
  EXPECT_EQ(j1, j3);
}

// SPH alone: the flyer plate floors the energy of ~400 particles a step (the sum of finish).
TEST(ThreadIndependence, SphFlyerPlateOnOneAndThreeThreads) {
  const std::vector<std::string> sets{"time.end_s=0.5e-6", "time.snapshot_interval_s=0"};
  const auto one = run_on("flyer-plate", sets, 1), three = run_on("flyer-plate", sets, 3);
  ASSERT_GT(one.energy_floor_events, 10000u);
  expect_same_bits(one, three);
}

// FE alone: the pencil-lead break's energy error is the FE update's sums (15+ blocks of nodes).
TEST(ThreadIndependence, FePlateOnOneAndThreeThreads) {
  const std::vector<std::string> sets{"resolution.fe_size_m=2e-3", "time.end_s=8e-6",
                                      "time.snapshot_interval_s=0"};
  const auto one = run_on("pencil-lead-break", sets, 1);
  const auto three = run_on("pencil-lead-break", sets, 3);
  ASSERT_GT(one.elements, 10000u);
  expect_same_bits(one, three);
}

}  // namespace
}  // namespace hvi::sim
