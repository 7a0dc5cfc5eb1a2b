// Grids of gaits (study/gait_grid.hpp), the sweep's fixed warm-start chains (sweep_runner.hpp) and
// the sweep's JSON and CSV (study_io.hpp): the order, the names and their refusals, and results
// that do not depend on the number of threads.
#include "engine/solution_io.hpp"
#include "reference_robot.hpp"
#include "refused_field.hpp"
#include "study/study_io.hpp"
#include "study/sweep_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>

namespace bopbop::study {
namespace {

using test_support::robot;

using test_support::refused_field;

TEST(GaitGrid, PointsAreInCOrderTheLastAxisFastest) {
  const GaitGrid grid{
      GaitParameters{},
      {{"step_period", {0.6, 0.7, 0.8}}, {"step_length", {0.15, 0.2}}, {"zmp_schedule[2].x", {0.01, 0.03}}}};
  EXPECT_EQ(grid_shape(grid), (std::vector<std::size_t>{3, 2, 2}));
  const std::vector<GaitParameters> gaits = grid_gaits(grid);
  ASSERT_EQ(gaits.size(), 12u);
  std::size_t k = 0;
  for (double t : {0.6, 0.7, 0.8})
    for (double l : {0.15, 0.2})
      for (double x : {0.01, 0.03}) {
        EXPECT_EQ(gaits[k].step_period, t);
        EXPECT_EQ(gaits[k].step_length, l);
        EXPECT_EQ(gaits[k].zmp_schedule[2].x, x);
        EXPECT_EQ(gaits[k].zmp_schedule[1].x, GaitParameters{}.zmp_schedule[1].x);  // the base's
        EXPECT_EQ(grid_coordinates(grid, k), (std::vector<double>{t, l, x}));
        ++k;
      }
}

TEST(GaitGrid, ParametersAreNamedAsInTheJson) {
  GaitParameters g;
  set_parameter(g, "zmp_schedule[0].y", 0.01);
  EXPECT_EQ(g.zmp_schedule[0].y, 0.01);
  EXPECT_EQ(parameter_value(g, "zmp_schedule[0].y"), 0.01);
  EXPECT_EQ(parameter_value(g, "step_length"), 0.204);
  const Sole& sole = robot().model.sole;
  EXPECT_EQ(parameter_range("zmp_schedule[4].x", sole).max, 0.5 * sole.length);
  EXPECT_EQ(parameter_range("zmp_schedule[4].y", sole).min, -0.5 * sole.width);
  EXPECT_EQ(parameter_range("step_period", sole).min, GaitParameters::kPeriod.min);
  for (const char* bad : {"cadence", "zmp_schedule[01].x", "zmp_schedule[1].z", "zmp_schedule[1]"})
    EXPECT_EQ(refused_field([&] { parameter_value(g, bad); }), bad);
  EXPECT_EQ(refused_field([&] { set_parameter(g, "zmp_schedule[3].x", 0); }), "zmp_schedule[3].x");
}

TEST(GaitGrid, BadGridsNameTheAxis) {
  GaitGrid grid;
  grid.axes = {{"step_period", {0.7}}, {"step_period", {0.8}}};
  EXPECT_EQ(refused_field([&] { grid_gaits(grid); }), "step_period");
  grid.axes = {{"step_length", {}}};
  EXPECT_EQ(refused_field([&] { grid_gaits(grid); }), "step_length");
  grid.axes = {{"zmp_schedule[5].y", {0.0}}};
  EXPECT_EQ(refused_field([&] { grid_gaits(grid); }), "zmp_schedule[5].y");
}

TEST(GaitGrid, TextFormsOfTheAxes) {
  const GridAxis axis = axis_from_text("step_period", "0.5:0.7:0.1", 10);
  EXPECT_EQ(axis.values, (std::vector<double>{0.5, 0.6, 0.7}));
  for (const char* bad : {"0.5:0.7", "0.5:0.7:0.1:1", "a:b:c", "0.5:0.7: 0.1", "0.7:0.5:0.1"})
    EXPECT_EQ(refused_field([&] { axis_from_text("step_period", bad, 10); }), "step_period") << bad;
  EXPECT_EQ(refused_field([] { axis_from_text("step_period", "0.5:1.2:0.001", 100); }), "step_period");
  const std::vector<GridAxis> zmp = zmp_axes_from_text("--zmp-y", 'y', "0=-0.01:0.01:0.01,2=0:0.02:0.02", 10);
  ASSERT_EQ(zmp.size(), 2u);
  EXPECT_EQ(zmp[0].parameter, "zmp_schedule[0].y");
  EXPECT_EQ(zmp[0].values, (std::vector<double>{-0.01, 0.0, 0.01}));
  EXPECT_EQ(zmp[1].parameter, "zmp_schedule[2].y");
  for (const char* bad : {"", "x=0:1:1", "1:0:0.1:0.01", "1=0:1:1,,"})
    EXPECT_EQ(refused_field([&] { zmp_axes_from_text("--zmp-y", 'y', bad, 10); }), "--zmp-y") << bad;
}

// Summaries with the one field two solves never share, the wall time, cleared.
std::vector<nlohmann::json> untimed(const std::vector<SweepResult>& results) {
  std::vector<nlohmann::json> out;
  for (const SweepResult& r : results) {
    nlohmann::json s = r.solution ? summary_to_json(r.solution->summary) : nlohmann::json(r.error_message);
    if (r.solution) s.erase("solve_time");
    out.push_back(s);
  }
  return out;
}

TEST(RunSweep, TheResultsDoNotDependOnTheThreads) {
  const std::vector<GaitParameters> gaits = sweep_grid({}, "step_length", range_values("L", 0.10, 0.30, 0.005, 100));
  ASSERT_EQ(gaits.size(), 41u);  // three chains, the last one short
  SweepOptions options;
  options.rate = 50;
  options.threads = 1;
  const auto one = untimed(run_sweep(robot(), gaits, options));
  for (int threads : {2, 3}) {
    options.threads = threads;
    EXPECT_EQ(untimed(run_sweep(robot(), gaits, options)), one) << threads << " threads";
  }
  // The first gait of each chain is solved cold: the same as a solve on its own, to the last digit.
  SolveOptions cold;
  cold.rate = 50;
  for (std::size_t first : {std::size_t{0}, kWarmChain, 2 * kWarmChain}) {
    nlohmann::json alone = summary_to_json(solve_gait(robot().model, robot().human, gaits[first], cold).summary);
    alone.erase("solve_time");
    EXPECT_EQ(one[first], alone) << "gait " << first;
  }
  // ... and a split at a chain boundary solves the same chains.
  options.threads = 2;
  const std::vector<GaitParameters> tail(gaits.begin() + kWarmChain, gaits.end());
  const auto second = untimed(run_sweep(robot(), tail, options));
  EXPECT_EQ(second, std::vector<nlohmann::json>(one.begin() + kWarmChain, one.end()));
}

TEST(SweepIo, CoordinatesColumnsAndRefusedPoints) {
  const GaitGrid grid{GaitParameters{}, {{"step_length", {0.2, 0.36}}, {"zmp_schedule[1].x", {0.0, 0.01}}}};
  SweepOptions options;
  options.rate = 50;
  const std::vector<SweepResult> results = run_sweep(robot(), grid_gaits(grid), options);
  const nlohmann::json j = sweep_json(grid.axes, results);
  ASSERT_EQ(j["results"].size(), 4u);
  EXPECT_EQ(j["axes"][1]["parameter"], "zmp_schedule[1].x");
  EXPECT_EQ(j["results"][1]["coordinates"], (nlohmann::json{{"step_length", 0.2}, {"zmp_schedule[1].x", 0.01}}));
  EXPECT_TRUE(j["results"][1].contains("summary"));
  EXPECT_EQ(j["results"][2]["error"]["field"], "step_length");  // 0.36 m is out of range
  std::ostringstream csv;
  write_sweep_csv(grid.axes, results, csv);
  std::istringstream lines(csv.str());
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("step_period,step_length,zmp_schedule[1].x,converged,iterations,", 0), 0u) << header;
  for (int i = 0; i < 3; ++i) std::getline(lines, row);
  EXPECT_EQ(row.rfind("0.75,0.36,0,false,", 0), 0u) << row;
  const std::string before_error = row.substr(0, row.find('"'));  // the message has commas of its own
  EXPECT_EQ(std::count(before_error.begin(), before_error.end(), ','), std::count(header.begin(), header.end(), ','));
  EXPECT_EQ(row.substr(before_error.size()), "\"" + results[2].error_message + "\"");
}

}  // namespace
}  // namespace bopbop::study
