// `mpirun -np N hvi ...`: the same outputs, bit for bit, on 1, 2 and 3 ranks and any threads
// per rank (par/comm.hpp, docs/mpi.md). The scene is the default one, coarse enough for seconds a
// run: gauges.h5, traces.csv, the snapshots and the location are compared byte for byte,
// summary.json but for its timing and "ranks". A checkpoint written on one rank count continues on
// another.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/e2e/cli_support.hpp"
#include "tests/summary_without_timing.hpp"

namespace hvi::test {
namespace {

nlohmann::json comparable_across_ranks(const fs::path& dir) {
  auto j = summary_without_timing(nlohmann::json::parse(slurp(dir / "summary.json")));
  j.erase("ranks"), j.erase("threads"), j.erase("exchange");
  return j;
}

class MpiCli : public Cli {
 protected:
  void SetUp() override {
#ifndef HVI_MPIEXEC
    GTEST_SKIP() << "this build has no MPI (HVI_MPI=OFF or libopenmpi-dev missing)";
#endif
    Cli::SetUp();
    // Open MPI refuses root (CI's containers) unless told twice.
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  }
  // hvi under mpirun on `ranks` processes (one core each or fewer: --oversubscribe).
  Result mpirun(int ranks, const std::string& args) {
#ifdef HVI_MPIEXEC
    const fs::path err = dir_ / "mpirun.err";
    const std::string cmd = std::string(HVI_MPIEXEC) + " -np " + std::to_string(ranks) +
                            " --oversubscribe " + HVI_EXE + " " + args + " >/dev/null 2>" +
                            err.string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(err)};
#else
    (void)ranks, (void)args;
    return {};
#endif
  }
  // A `run` stopped by SIGINT on one rank and continued on `ranks` ends with the uninterrupted
  // run's gauges, arrivals and summary.
  void expect_restart_on(int ranks, const std::string& sets) {
    const fs::path whole = dir_ / "whole", parts = dir_ / "parts";
    ASSERT_EQ(run("run " + scene_ + sets + " --out " + whole.string()).code, 0);
    std::vector<std::string> args{HVI_EXE, "run", scene_};
    std::istringstream words(sets);
    for (std::string w; words >> w;) args.push_back(w);
    args.insert(args.end(), {"--out", parts.string()});
    ASSERT_EQ(interrupt_when(args, parts / "snapshots" / "particles_00001.h5"), 130);
    const Result r = mpirun(ranks, "run " + scene_ + sets + " --out " + parts.string() +
                                       " --restart " + (parts / "checkpoint.h5").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(whole / "gauges.h5"), slurp(parts / "gauges.h5"));
    EXPECT_EQ(slurp(whole / "arrivals.csv"), slurp(parts / "arrivals.csv"));
    EXPECT_EQ(comparable_across_ranks(whole), comparable_across_ranks(parts));
  }
  const std::string scene_ = data("scenes/default.toml");
  const std::string sets_ =
      " --set resolution.sph_spacing_m=0.8e-3 --set resolution.fe_size_m=2e-3"
      " --set time.end_s=20e-6 --set time.snapshot_interval_s=5e-6 --threads 1 --no-scalograms"
      " --quiet";
};

void expect_same_outputs(const fs::path& a, const fs::path& b) {
  // location.json carries its timing and command line; summary.json holds the location too.
  for (const char* f : {"gauges.h5", "traces.csv", "arrivals.csv", "snapshots/particles_00002.h5",
                        "snapshots/plate_00002.h5"})
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f << " differs between " << a << " and " << b;
  EXPECT_EQ(comparable_across_ranks(a), comparable_across_ranks(b));
}

TEST_F(MpiCli, RunIsBitIdenticalOnOneTwoAndThreeRanks) {
  const fs::path one = dir_ / "one", two = dir_ / "two", three = dir_ / "three";
  ASSERT_EQ(run("run " + scene_ + sets_ + " --out " + one.string()).code, 0);
  // Two ranks of two threads each: neither the rank count nor the thread count shows.
  std::string two_threads = sets_;
  two_threads.replace(two_threads.find("--threads 1"), 11, "--threads 2");
  Result r = mpirun(2, "run " + scene_ + two_threads + " --out " + two.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = mpirun(3, "run " + scene_ + sets_ + " --out " + three.string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_outputs(one, two);
  expect_same_outputs(one, three);
  const auto s2 = nlohmann::json::parse(slurp(two / "summary.json"));
  EXPECT_EQ(s2["ranks"], 2);
  EXPECT_EQ(s2["threads"], 2);
  const auto s3 = nlohmann::json::parse(slurp(three / "summary.json"));
  EXPECT_EQ(s3["ranks"], 3);
  // The exchange is measured (par::Traffic): bytes and calls a step, the halo's particle
  // records; one rank moves nothing and reports nothing. The corrected pass's halo is 4 cells
  // deep: on 3 ranks this coarse scene's tiles are thinner than that, so a particle goes to
  // more ranks than on 2.
  EXPECT_FALSE(nlohmann::json::parse(slurp(one / "summary.json")).contains("exchange"));
  const double per_step2 = s2["exchange"]["bytes_per_step"].get<double>();
  EXPECT_GT(per_step2, 0.0);
  EXPECT_NEAR(s2["exchange"]["bytes"].get<double>(), per_step2 * s2["sph_steps"].get<double>(),
              1e-6 * s2["exchange"]["bytes"].get<double>());
  EXPECT_GT(s2["exchange"]["calls_rank0"].get<double>(), s2["sph_steps"].get<double>());
  EXPECT_GE(s2["exchange"]["seconds_rank0"].get<double>(), 0.0);
  const double halo2 = s2["exchange"]["halo_particles_per_step"].get<double>();
  const double halo3 = s3["exchange"]["halo_particles_per_step"].get<double>();
  EXPECT_GT(halo2, 0.0);
  EXPECT_GT(halo3, halo2);
  // Rank 0 alone writes: nothing else appears beside the outputs.
  EXPECT_FALSE(fs::exists(two / "checkpoint.h5"));
}

// The particles are distributed (sim/sph/halo.hpp): each rank owns the particles of a tile of
// cells and receives a halo 2 cells deep (4 with the kernel correction, the test above). Without
// the correction: 1 rank, 2 ranks of 2 threads and 3 ranks give the same outputs, and 2 ranks
// send each other a part of the particles a step. On 3 ranks this coarse scene has tiles a few
// cells wide, so a rank's halo reaches past its neighbours' tiles.
TEST_F(MpiCli, DistributedParticlesGiveTheBitsOfOneRank) {
  const std::string plain = sets_ + " --set physics.kernel_correction=false";
  const fs::path one = dir_ / "one", two = dir_ / "two", three = dir_ / "three";
  ASSERT_EQ(run("run " + scene_ + plain + " --out " + one.string()).code, 0);
  std::string two_threads = plain;
  two_threads.replace(two_threads.find("--threads 1"), 11, "--threads 2");
  Result r = mpirun(2, "run " + scene_ + two_threads + " --out " + two.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = mpirun(3, "run " + scene_ + plain + " --out " + three.string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_outputs(one, two);
  expect_same_outputs(one, three);
  const auto s2 = nlohmann::json::parse(slurp(two / "summary.json"));
  const double particles = s2["particles"].get<double>();
  ASSERT_TRUE(s2["exchange"].contains("halo_particles_per_step")) << s2["exchange"];
  const double halo = s2["exchange"]["halo_particles_per_step"].get<double>();
  EXPECT_GT(halo, 0.0);
  EXPECT_LT(halo, particles);
}

// The tiles of a recursive bisection (sim/sph/halo.hpp): 4 ranks cut the plane into 2 x 2,
// whose halos reach across y as well as z, and give the bits of one rank. The tiles of the last
// step (summary exchange.sph_tiles_m) cover the frame once.
TEST_F(MpiCli, FourRanksTileThePlaneAndGiveTheBitsOfOneRank) {
  const std::string plain = sets_ + " --set physics.kernel_correction=false";
  const fs::path one = dir_ / "one", four = dir_ / "four";
  ASSERT_EQ(run("run " + scene_ + plain + " --out " + one.string()).code, 0);
  const Result r = mpirun(4, "run " + scene_ + plain + " --out " + four.string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_outputs(one, four);
  const auto ex = nlohmann::json::parse(slurp(four / "summary.json"))["exchange"];
  ASSERT_TRUE(ex.contains("sph_tiles_m")) << ex;
  const auto tiles = ex["sph_tiles_m"].get<std::vector<std::array<double, 4>>>();
  ASSERT_EQ(tiles.size(), 4u);
  double y0 = tiles[0][0], y1 = tiles[0][1], z0 = tiles[0][2], z1 = tiles[0][3], area = 0.0;
  std::vector<double> y_cuts, z_cuts;
  for (const auto& t : tiles) {
    EXPECT_LT(t[0], t[1]);
    EXPECT_LT(t[2], t[3]);
    y0 = std::min(y0, t[0]), y1 = std::max(y1, t[1]), z0 = std::min(z0, t[2]),
    z1 = std::max(z1, t[3]);
    area += (t[1] - t[0]) * (t[3] - t[2]);
    y_cuts.push_back(t[0]), z_cuts.push_back(t[2]);
  }
  EXPECT_NEAR(area, (y1 - y0) * (z1 - z0), 1e-9 * area);  // no overlap, no gap
  std::sort(y_cuts.begin(), y_cuts.end());
  std::sort(z_cuts.begin(), z_cuts.end());
  EXPECT_LT(y_cuts.front(), y_cuts.back()) << "no tile is cut across y";
  EXPECT_LT(z_cuts.front(), z_cuts.back()) << "no tile is cut across z";
}

// A checkpoint of distributed particles is the whole state: a run stopped on one rank
// continues on three and ends with the uninterrupted run's outputs.
TEST_F(MpiCli, DistributedCheckpointOfOneRankContinuesOnThree) {
  expect_restart_on(3, sets_ + " --set physics.kernel_correction=false");
}

// The pair terms beside the default ones, on 2 ranks against 1: the kernel correction (its
// halo is 4 cells deep), the viscosity switch (its scales are part of a particle's record) and
// the Riemann solver's pass (its slots carry rho c and the Hugoniot slope), with and without
// the correction.
TEST_F(MpiCli, CorrectedAndSwitchedPassesAreBitIdenticalOnTwoRanks) {
  std::string shorter = sets_;  // `simulate` draws no scalograms
  shorter.erase(shorter.find(" --no-scalograms"), 16);
  shorter.replace(shorter.find("time.end_s=20e-6"), 16, "time.end_s=6e-6");
  for (const std::string physics :
       {" --set physics.kernel_correction=true",
        " --set physics.viscosity_switch=\"morris_monaghan\" --set physics.viscosity_alpha=2"
        " --set physics.viscosity_alpha_min=1",
        " --set physics.kernel_correction=false --set physics.riemann_solver=two_shock"
        " --set physics.viscosity_beta=6",
        " --set physics.kernel_correction=true --set physics.riemann_solver=two_shock"
        " --set physics.viscosity_beta=6"}) {
    const fs::path one = dir_ / "one", two = dir_ / "two";
    fs::remove_all(one), fs::remove_all(two);
    ASSERT_EQ(run("simulate " + scene_ + shorter + physics + " --out " + one.string()).code, 0)
        << physics;
    const Result r = mpirun(2, "simulate " + scene_ + shorter + physics + " --out " + two.string());
    ASSERT_EQ(r.code, 0) << physics << ": " << r.err;
    EXPECT_EQ(slurp(one / "gauges.h5"), slurp(two / "gauges.h5")) << physics;
    EXPECT_EQ(comparable_across_ranks(one), comparable_across_ranks(two)) << physics;
  }
}

TEST_F(MpiCli, CheckpointOfOneRankContinuesOnTwo) {
  expect_restart_on(2, sets_);
}

// The FE far field is distributed too: a rank updates the nodes of its own rows
// (sim/fe/solver_share.cpp). A checkpoint and a plate snapshot written on two ranks gather every
// node and particle: the run continued from it on one rank ends with the uninterrupted run's
// gauges and snapshots.
TEST_F(MpiCli, CheckpointOfTwoRanksContinuesOnOne) {
  std::string whole_run = sets_;  // `simulate` draws no scalograms
  whole_run.erase(whole_run.find(" --no-scalograms"), 16);
  std::string first_half = whole_run;
  first_half.replace(first_half.find("time.end_s=20e-6"), 16, "time.end_s=6e-6");
  const fs::path whole = dir_ / "whole", parts = dir_ / "parts";
  ASSERT_EQ(run("simulate " + scene_ + whole_run + " --out " + whole.string()).code, 0);
  // A checkpoint at every step: the last one is the state before the run's last step.
  Result r = mpirun(2, "simulate " + scene_ + first_half + " --checkpoint-interval-s 1e-9 --out " +
                           parts.string());
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(parts / "checkpoint.h5"));
  EXPECT_EQ(slurp(whole / "snapshots/plate_00001.h5"), slurp(parts / "snapshots/plate_00001.h5"));
  r = run("simulate " + scene_ + whole_run + " --out " + parts.string() + " --restart " +
          (parts / "checkpoint.h5").string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"gauges.h5", "snapshots/plate_00004.h5", "snapshots/particles_00004.h5"})
    EXPECT_EQ(slurp(whole / f), slurp(parts / f)) << f;
}

// Gauges inside the particles on every rank's tile: fixed probes at several points (y, z) up to
// the far corner of the particles (where the third rank's tile lies), a probe that follows the
// material and a sensor whose faces the particles give. Each is sampled by the rank whose tile
// holds it, from its halo brought up to date
// (sph::Solver::sample), and the energy sums take every rank's terms in particle order: no
// gathering of the particles, and the gauges of one rank, bit for bit, on two and three.
TEST_F(MpiCli, GaugesInTheParticlesAreSampledWhereTheirTileIs) {
  const fs::path scene = dir_ / "gauges.toml";
  std::ofstream(scene) << slurp(scene_) << R"(
[[probes]]
id = "z2"
x_m = 0.0
y_m = 0.002
z_m = 0.002

[[probes]]
id = "z4"
x_m = 0.0
y_m = 0.001
z_m = 0.004

[[probes]]
id = "z6"
x_m = 0.0005
y_m = 0.003
z_m = 0.0055

[[probes]]
id = "y6"
x_m = 0.0
y_m = 0.0055
z_m = 0.0055

[[probes]]
id = "follows"
x_m = -0.0005
y_m = 0.0015
z_m = 0.005
follow = "material"

[[sensors]]
id = "S5"
y_m = 0.003
z_m = 0.005
)";
  std::string sets = sets_;
  sets.erase(sets.find(" --no-scalograms"), 16);
  sets.replace(sets.find("time.end_s=20e-6"), 16, "time.end_s=8e-6");
  const fs::path one = dir_ / "one", two = dir_ / "two", three = dir_ / "three";
  ASSERT_EQ(run("simulate " + scene.string() + sets + " --out " + one.string()).code, 0);
  Result r = mpirun(2, "simulate " + scene.string() + sets + " --out " + two.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = mpirun(3, "simulate " + scene.string() + sets + " --out " + three.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s1 = nlohmann::json::parse(slurp(one / "summary.json"));
  auto gauge = [&](const std::string& id) {
    for (const auto& g : s1["gauges"])
      if (g["id"] == id) return g;
    return nlohmann::json{};
  };
  for (const char* id : {"z2", "z4", "z6", "y6", "follows"}) {
    const auto g = gauge(id);
    EXPECT_EQ(g["source"], "sph") << id << ": " << g;
    EXPECT_GT(g["peak_pressure_pa"].get<double>(), 0.0) << id << ": " << g;
  }
  EXPECT_EQ(gauge("S5")["source"], "sph") << gauge("S5");
  EXPECT_EQ(slurp(one / "gauges.h5"), slurp(two / "gauges.h5"));
  EXPECT_EQ(slurp(one / "gauges.h5"), slurp(three / "gauges.h5"));
  EXPECT_EQ(comparable_across_ranks(one), comparable_across_ranks(two));
  EXPECT_EQ(comparable_across_ranks(one), comparable_across_ranks(three));
}

// study.csv less its cpu_s and wall_s columns (the 7th and 8th here), row by row.
std::vector<std::string> study_rows_without_timing(const fs::path& csv) {
  std::vector<std::string> rows;
  std::istringstream in(slurp(csv));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string c; std::getline(fields, c, ',');) cells.push_back(c);
    std::string kept;
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (k != 6 && k != 7) kept += cells[k] + ",";
    rows.push_back(kept);
  }
  return rows;
}

TEST_F(MpiCli, StudySharesItsVariantsBetweenTheRanks) {
  const std::string grid = "study " + scene_ +
                           " --set time.end_s=1e-6 --simulate-only --metric energy_error"
                           " --vary resolution.sph_spacing_m=0.8e-3,0.4e-3"
                           " --vary resolution.fe_size_m=2e-3 --threads 1 --quiet --out ";
  const fs::path one = dir_ / "one", two = dir_ / "two";
  ASSERT_EQ(run(grid + one.string()).code, 0);
  const Result r = mpirun(2, grid + two.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = study_rows_without_timing(two / "study.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows, study_rows_without_timing(one / "study.csv"));
  EXPECT_NE(rows[1].find(",done,"), std::string::npos) << rows[1];
  EXPECT_NE(rows[2].find(",done,"), std::string::npos) << rows[2];
  EXPECT_TRUE(fs::exists(two / "study.png"));
  // Each variant ran as a serial child: its summary says one rank.
  for (const char* v : {"v000", "v001"})
    EXPECT_EQ(nlohmann::json::parse(slurp(two / "runs" / v / "summary.json"))["ranks"], 1) << v;
}

TEST_F(MpiCli, BadInputIsExitTwoOnEveryRank) {
  const Result r = mpirun(2, "simulate " + scene_ + " --set projectile.velocity_m_s=-1 --out " +
                                 (dir_ / "bad").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("projectile.velocity_m_s"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "summary.json"));
}

}  // namespace
}  // namespace hvi::test
