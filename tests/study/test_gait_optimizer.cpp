// The search for the cheapest gait (study/gait_optimizer.hpp), checked by computations of its
// own: a fine sweep around the optimum, the optimum's neighbours solved cold, refused gaits never
// taken, the speed held, the same path on any number of threads, and every refusal named.
#include "reference_robot.hpp"
#include "refused_field.hpp"
#include "study/gait_optimizer.hpp"
#include "study/sweep_runner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace bopbop::study {
namespace {

using test_support::robot;

OptimizeOptions vary(const std::vector<std::string>& parameters, Criterion criterion = Criterion::energy_per_metre) {
  OptimizeOptions options;
  options.criterion = criterion;
  for (const std::string& p : parameters) options.vary.push_back(full_bound(p, robot().model.sole));
  return options;
}

double cold_value(Criterion criterion, const GaitParameters& gait) {
  return criterion_value(criterion, solve_gait(robot().model, robot().human, gait));
}

// At the highest rate: at 250 Hz the summary's energy ripples by about 0.05 % as T moves (the torque
// jumps at the ZMP schedule's breakpoints fall between samples), and the search would find a dip of
// the ripple (docs/results.md, "The cheapest gait").
TEST(Optimizer, TheCheapestPeriodIsTheMinimumOfAFineSweep) {
  OptimizeOptions options = vary({"step_period"});
  options.rate = SolveOptions::kRate.max;
  const OptimizeResult r = optimize_gait(robot(), GaitParameters{}, options);
  EXPECT_EQ(r.stop, "converged");
  SweepOptions fine;
  fine.rate = options.rate;
  const std::vector<SweepResult> sweep =
      run_sweep(robot(), sweep_grid({}, "step_period", range_values("T", 0.69, 0.74, 0.001, 100)), fine);
  double lowest = std::numeric_limits<double>::infinity(), at = 0;
  for (const SweepResult& s : sweep) {
    ASSERT_TRUE(s.solution) << s.error_message;
    const double value = criterion_value(Criterion::energy_per_metre, *s.solution);
    if (value < lowest) lowest = value, at = s.gait.step_period;
  }
  EXPECT_LE(r.value, lowest * (1 + 1e-5));             // no grid point is cheaper, to the ripple left at 5 kHz
  EXPECT_NEAR(r.optimum.gait.step_period, at, 0.002);  // and it lies where the grid's lowest is
  EXPECT_LT(r.value, r.reference_value);               // cheaper than the paper's 0.75 s
  EXPECT_EQ(r.reference->gait.step_period, GaitParameters{}.step_period);
  EXPECT_EQ(r.value, criterion_value(Criterion::energy_per_metre, r.optimum));
}

TEST(Optimizer, NoNeighbourOfTheOptimumIsCheaper) {
  const OptimizeResult r =
      optimize_gait(robot(), GaitParameters{}, vary({"zmp_schedule[0].x", "zmp_schedule[1].x", "zmp_schedule[2].x"}));
  ASSERT_EQ(r.stop, "converged");
  for (const SearchBound& b : r.bounds) {
    for (double sign : {-1.0, 1.0}) {
      GaitParameters neighbour = r.optimum.gait;
      const double value = parameter_value(neighbour, b.parameter) + sign * r.step * (b.max - b.min);
      if (value < b.min || value > b.max) continue;
      set_parameter(neighbour, b.parameter, value);
      EXPECT_GE(cold_value(r.criterion, neighbour), r.value * (1 - 1e-9)) << b.parameter << " " << value;
    }
  }
  for (std::size_t i = 1; i < r.path.size(); ++i) EXPECT_LT(r.path[i].value, r.path[i - 1].value);  // moves only down
  EXPECT_EQ(r.path.front().gait.zmp_schedule[1].x, GaitParameters{}.zmp_schedule[1].x);             // from the start
}

TEST(Optimizer, RefusedGaitsAreNeverTaken) {
  // A short, long step with the ZMP on one point: no periodic gait past about 5 cm from the sole's centre.
  GaitParameters start;
  start.step_period = 0.5;
  start.step_length = 0.34;
  start.zmp_schedule = {{1.0, 0.0, 0.0}};
  const OptimizeResult r = optimize_gait(robot(), start, vary({"zmp_schedule[0].x"}, Criterion::peak_power));
  EXPECT_GT(r.infeasible, 0);
  for (const SearchStep& s : r.path) EXPECT_TRUE(std::isfinite(s.value));
  GaitParameters edge = start;
  edge.zmp_schedule[0].x = 0.076;
  EXPECT_THROW(solve_gait(robot().model, robot().human, edge), InfeasibleGait);  // what the search was refused
  SweepOptions options;
  const std::vector<SweepResult> sweep =
      run_sweep(robot(), sweep_grid(start, "zmp_schedule[0].x", range_values("x", -0.076, 0.076, 0.004, 100)), options);
  for (const SweepResult& s : sweep) {
    if (!s.solution) continue;
    EXPECT_GE(criterion_value(Criterion::peak_power, *s.solution), r.value * (1 - 1e-6)) << s.gait.zmp_schedule[0].x;
  }
}

TEST(Optimizer, AFixedSpeedHoldsLengthOverPeriod) {
  OptimizeOptions options = vary({"step_period", "zmp_schedule[2].x"}, Criterion::mean_power);
  options.speed = 0.3;
  const OptimizeResult r = optimize_gait(robot(), GaitParameters{}, options);
  for (const SearchStep& s : r.path) EXPECT_NEAR(s.gait.step_length, 0.3 * s.gait.step_period, 1e-15);
  EXPECT_DOUBLE_EQ(r.optimum.gait.step_length / r.optimum.gait.step_period, 0.3);
  EXPECT_GE(r.bounds[0].min, GaitParameters::kLength.min / 0.3);  // step_period's bounds keep L in range
  EXPECT_LE(r.bounds[0].max, GaitParameters::kLength.max / 0.3);
}

TEST(Optimizer, ThePathIsTheSameOnAnyNumberOfThreads) {
  OptimizeOptions options = vary({"step_period", "zmp_schedule[1].x"}, Criterion::positive_work_per_metre);
  options.threads = 1;
  const OptimizeResult one = optimize_gait(robot(), GaitParameters{}, options);
  options.threads = 3;
  const OptimizeResult three = optimize_gait(robot(), GaitParameters{}, options);
  ASSERT_EQ(one.path.size(), three.path.size());
  for (std::size_t i = 0; i < one.path.size(); ++i) EXPECT_EQ(one.path[i].value, three.path[i].value);
  EXPECT_EQ(one.evaluations, three.evaluations);
  const Summary& s = one.optimum.summary;
  EXPECT_DOUBLE_EQ(one.value, s.mean_positive_power * one.optimum.gait.step_period / one.optimum.gait.step_length);
}

TEST(Optimizer, TheEvaluationBudgetStopsTheSearch) {
  OptimizeOptions options = vary({"step_period", "step_length"});
  options.max_evaluations = 7;
  const OptimizeResult r = optimize_gait(robot(), GaitParameters{}, options);
  EXPECT_EQ(r.stop, "max_evaluations");
  EXPECT_EQ(r.evaluations, 7);
}

using test_support::refused_field;

std::string refused(const OptimizeOptions& options, const GaitParameters& start = {}) {
  try {
    optimize_gait(robot(), start, options);
  } catch (const ParameterError& e) {
    return e.field();
  }
  return "";
}

TEST(Optimizer, BadSearchesNameTheField) {
  EXPECT_EQ(refused(vary({})), "vary");
  OptimizeOptions named = vary({"step_period"});
  named.vary[0] = {"cadence", 0.0, 1.0};
  EXPECT_EQ(refused(named), "cadence");
  named.vary[0] = {"zmp_schedule[3].x", 0.0, 0.01};  // the schedule has segments 0 to 2
  EXPECT_EQ(refused(named), "zmp_schedule[3].x");
  named.vary = {full_bound("step_period", robot().model.sole), full_bound("step_period", robot().model.sole)};
  EXPECT_EQ(refused(named), "step_period");
  EXPECT_EQ(refused_field([] { full_bound("cadence", robot().model.sole); }), "cadence");
  OptimizeOptions narrow = vary({"step_period"});
  narrow.vary[0].min = 0.3;
  EXPECT_EQ(refused(narrow), "step_period");
  narrow.vary[0].min = narrow.vary[0].max;
  EXPECT_EQ(refused(narrow), "step_period");
  OptimizeOptions speed = vary({"step_length"});
  speed.speed = 0.3;
  EXPECT_EQ(refused(speed), "step_length");
  speed = vary({"step_period"});
  speed.speed = 2.0;
  EXPECT_EQ(refused(speed), "speed");
  speed.speed = 0.05;  // L = 0.05 T would need T >= 1 s, and step_period is bounded to 0.5 to 0.8 s here
  speed.vary[0].max = 0.8;
  EXPECT_EQ(refused(speed), "speed");
  OptimizeOptions budget = vary({"step_period"});
  budget.max_evaluations = 0;
  EXPECT_EQ(refused(budget), "max_evaluations");
  budget = vary({"step_period"});
  budget.tolerance = 0.5;
  EXPECT_EQ(refused(budget), "tolerance");
  GaitParameters outside;
  outside.zmp_schedule[0].x = 0.2;  // off the sole: the start is checked against the body
  EXPECT_EQ(refused(vary({"step_period"}), outside), "zmp_schedule[0].x");
  GaitParameters infeasible;
  infeasible.step_period = 0.5;
  infeasible.step_length = 0.34;
  infeasible.zmp_schedule = {{1.0, 0.076, -0.0275}};
  EXPECT_THROW(optimize_gait(robot(), infeasible, vary({"zmp_schedule[0].y"})), InfeasibleGait);
  EXPECT_EQ(criterion_from_name("peak_power"), Criterion::peak_power);
  EXPECT_THROW(criterion_from_name("cost"), ParameterError);
}

}  // namespace
}  // namespace bopbop::study
