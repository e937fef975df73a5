// hvi::study: the grid, the convergence fit against series of known order, the Pareto front,
// the durations of --plan, and the figure.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <fmt/core.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.hpp"
#include "study/analysis.hpp"
#include "study/grid.hpp"
#include "study/plan.hpp"
#include "study/plot.hpp"

namespace hvi::study {
namespace {

TEST(StudyGrid, ParsesKeyAndValuesAsTyped) {
  const Vary v = parse_vary("resolution.sph_spacing_m=0.8e-3, 0.4e-3,0.2e-3");
  EXPECT_EQ(v.key, "resolution.sph_spacing_m");
  EXPECT_EQ(v.values, (std::vector<std::string>{"0.8e-3", "0.4e-3", "0.2e-3"}));
  EXPECT_EQ(parse_vary("physics.eos=shock").values.size(), 1u);
}

TEST(StudyGrid, RefusesMalformedVary) {
  for (const char* bad :
       {"resolution.sph_spacing_m", "=1,2", "a=1,,2", "a=1,2,1", "a b=1", "a=", "a=1,"})
    EXPECT_THROW(parse_vary(bad), InputError) << bad;
}

TEST(StudyGrid, ExpandsTheCartesianProductLastKeyFastest) {
  const auto vs = expand({parse_vary("a=1,2,3"), parse_vary("b=x,y")});
  ASSERT_EQ(vs.size(), 6u);
  EXPECT_EQ(vs[0].id, "v000");
  EXPECT_EQ(vs[5].id, "v005");
  EXPECT_EQ(vs[1].overrides(), (std::vector<std::string>{"a=1", "b=y"}));
  EXPECT_EQ(vs[4].overrides(), (std::vector<std::string>{"a=3", "b=x"}));
  EXPECT_THROW(expand({}), InputError);
  EXPECT_THROW(expand({parse_vary("a=1"), parse_vary("a=2")}), InputError);
}

// Rows of a study of key h with metric m = f(h) in groups g = 1, 2.
std::vector<Row> rows_of(const std::string& metric, const std::vector<double>& hs,
                         double (*f)(double, int), int groups = 1) {
  std::vector<Row> rows;
  for (int g = 1; g <= groups; ++g)
    for (double h : hs) {
      Row r;
      r.id = fmt::format("v{:03}", rows.size());
      r.settings = {{"resolution.sph_spacing_m", std::to_string(h)},
                    {"resolution.fe_size_m", std::to_string(g)}};
      r.metrics[metric] = f(h, g);
      r.cpu_s = 1.0 / (h * h * h);
      r.status = "done";
      rows.push_back(r);
    }
  return rows;
}

TEST(StudyConvergence, RichardsonRecoversOrderAndLimitOfASecondOrderSeries) {
  // f = f* + C h^2 with f* = 5 mm, the finest three of four spacings in ratio 2.
  const auto rows = rows_of(
      "hole_diameter_m", {0.8, 0.4, 0.2, 0.1},
      [](double h, int g) { return 5e-3 + 1e-3 * g * h * h; }, 2);
  ASSERT_EQ(resolution_key(rows), "resolution.sph_spacing_m");
  const Convergence c = converge(rows, "hole_diameter_m", "resolution.sph_spacing_m");
  ASSERT_EQ(c.groups.size(), 2u);
  for (const auto& g : c.groups) {
    ASSERT_TRUE(g.order && g.reference) << g.note;
    EXPECT_NEAR(*g.order, 2.0, 1e-6);
    EXPECT_NEAR(*g.reference, 5e-3, 1e-12);
    EXPECT_TRUE(g.converging);
    EXPECT_EQ(g.h.front(), 0.1);  // ascending
  }
  EXPECT_EQ(c.groups[1].label(), "resolution.fe_size_m=2");
  // The plotted value is the distance from the extrapolated limit.
  EXPECT_NEAR(*deviation(rows, 0, "hole_diameter_m", c), 1e-3 * 0.64, 1e-12);
}

TEST(StudyConvergence, ErrorMetricsFitTheirOrderAgainstZero) {
  const auto rows =
      rows_of("error_m", {0.8, 0.5, 0.2}, [](double h, int) { return 3e-4 * std::pow(h, 1.5); });
  const Convergence c = converge(rows, "error_m", "resolution.sph_spacing_m");
  ASSERT_EQ(c.groups.size(), 1u);
  ASSERT_TRUE(c.groups[0].order);
  EXPECT_NEAR(*c.groups[0].order, 1.5, 1e-9);
  EXPECT_EQ(*c.groups[0].reference, 0.0);
  EXPECT_DOUBLE_EQ(*deviation(rows, 2, "error_m", c), 3e-4 * std::pow(0.2, 1.5));
}

TEST(StudyConvergence, ClaimsNoLimitWithoutAnAsymptoticRange) {
  // Oscillating in h: no monotone convergence, so no Richardson value.
  auto rows = rows_of("hole_diameter_m", {0.8, 0.4, 0.2},
                      [](double h, int) { return h == 0.4 ? 2.0 : 1.0; });
  Convergence c = converge(rows, "hole_diameter_m", "resolution.sph_spacing_m");
  EXPECT_FALSE(c.groups[0].reference);
  EXPECT_FALSE(c.groups[0].converging);
  EXPECT_NE(c.groups[0].note.find("monotone"), std::string::npos);
  EXPECT_EQ(*deviation(rows, 1, "hole_diameter_m", c), 2.0);  // the value itself
  // Spacings not in a constant ratio.
  rows = rows_of("hole_diameter_m", {0.8, 0.3, 0.2}, [](double h, int) { return h * h; });
  c = converge(rows, "hole_diameter_m", "resolution.sph_spacing_m");
  EXPECT_FALSE(c.groups[0].reference);
  EXPECT_NE(c.groups[0].note.find("ratio"), std::string::npos);
  // A failed run is left out of the fit.
  rows = rows_of("hole_diameter_m", {0.8, 0.4, 0.2}, [](double h, int) { return 1 + h; });
  rows[0].status = "failed (exit 1): unstable";
  c = converge(rows, "hole_diameter_m", "resolution.sph_spacing_m");
  EXPECT_FALSE(c.groups[0].reference);
  EXPECT_FALSE(deviation(rows, 0, "hole_diameter_m", c));
}

TEST(StudyPareto, KeepsOnlyTheRunsNothingBeats) {
  //            0    1    2    3    4
  const std::vector<double> cpu{1.0, 2.0, 3.0, 2.5, 2.0};
  const std::vector<double> val{5.0, 3.0, 1.0, 4.0, 3.0};
  // 3 is beaten by 1; 1 and 4 tie (neither beats the other).
  EXPECT_EQ(pareto_front(cpu, val), (std::vector<std::size_t>{0, 1, 4, 2}));
}

TEST(StudyPlan, ParsesDurations) {
  EXPECT_EQ(parse_duration("30min"), 1800.0);
  EXPECT_EQ(parse_duration("2h"), 7200.0);
  EXPECT_EQ(parse_duration("90s"), 90.0);
  EXPECT_EQ(parse_duration("1.5h"), 5400.0);
  EXPECT_EQ(parse_duration("600"), 600.0);
  for (const char* bad : {"", "min", "-5min", "0", "nan", "inf", "30 parsecs", "1e400"})
    EXPECT_THROW(parse_duration(bad), InputError) << bad;
}

TEST(StudyPlot, DrawsAFigureForFinishedAndForNoRuns) {
  const auto dir = std::filesystem::temp_directory_path() / "hvi_study_plot_test";
  std::filesystem::create_directories(dir);
  auto rows = rows_of(
      "hole_diameter_m", {0.8, 0.4, 0.2}, [](double h, int g) { return 5e-3 + 1e-3 * g * h * h; },
      2);
  const Convergence c = converge(rows, "hole_diameter_m", "resolution.sph_spacing_m");
  render_png(dir / "a.png", rows, "hole_diameter_m", c, {0, 1, 2});
  const cv::Mat a = cv::imread((dir / "a.png").string());
  EXPECT_EQ(a.cols, 1000);
  for (auto& r : rows) r.status = "pending";
  render_png(dir / "b.png", rows, "hole_diameter_m", converge(rows, "hole_diameter_m", ""), {});
  EXPECT_FALSE(cv::imread((dir / "b.png").string()).empty());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hvi::study
