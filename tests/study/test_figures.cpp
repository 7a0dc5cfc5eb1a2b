// The trends of the paper's section 4 on BopBop's own sweeps (the study `bopbop figures` draws).
// Where BopBop reproduces a claim the test asserts the claim; where docs/results.md reports it
// as not reproduced, the test asserts what BopBop does instead, so that a change is noticed.
#include "reference_robot.hpp"
#include "study/figures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bopbop::study {
namespace {

using test_support::robot;
const FigureStudy& study() {
  static const FigureStudy s = compute_figure_study(robot(), paper_figure_settings());
  return s;
}

using Quantity = double (*)(const StudyPoint&);
double period(const StudyPoint& p) { return p.gait.step_period; }
double length(const StudyPoint& p) { return p.gait.step_length; }
double lateral_excursion(const StudyPoint& p) { return p.summary.pen_lateral_excursion; }
double fore_aft_excursion(const StudyPoint& p) { return p.summary.pen_forward_excursion; }
double power(const StudyPoint& p) { return p.summary.mean_power; }
double energy_per_metre(const StudyPoint& p) { return p.summary.energy_per_metre; }
double waist_energy(const StudyPoint& p) { return p.waist_energy_per_metre; }
double leg_energy(const StudyPoint& p) { return p.summary.energy_per_metre - p.waist_energy_per_metre; }
double inclination(const StudyPoint& p) { return p.summary.trunk_inclination_mean; }

std::size_t index_at(const Sweep& sweep, Quantity swept, double value) {
  for (std::size_t i = 0; i < sweep.points.size(); ++i)
    if (std::abs(swept(sweep.points[i]) - value) < 1e-9) return i;
  ADD_FAILURE() << "no grid point at " << value;
  return 0;
}

// Succeeds when `q` moves in `direction` (+1 up, -1 down) at every step of points first..last,
// or names the first step that does not.
::testing::AssertionResult moves(const Sweep& sweep, Quantity swept, Quantity q, int direction, std::size_t first,
                                 std::size_t last) {
  for (std::size_t i = first; i < last; ++i) {
    const StudyPoint &a = sweep.points[i], &b = sweep.points[i + 1];
    if (direction * (q(b) - q(a)) <= 0)
      return ::testing::AssertionFailure() << (direction > 0 ? "does not rise" : "does not fall") << " from "
                                           << swept(a) << " (" << q(a) << ") to " << swept(b) << " (" << q(b) << ")";
  }
  return ::testing::AssertionSuccess();
}
::testing::AssertionResult moves(const Sweep& sweep, Quantity swept, Quantity q, int direction) {
  return moves(sweep, swept, q, direction, 0, sweep.points.size() - 1);
}

std::size_t index_of_min(const Sweep& sweep, Quantity q) {
  const auto it = std::min_element(sweep.points.begin(), sweep.points.end(),
                                   [q](const StudyPoint& a, const StudyPoint& b) { return q(a) < q(b); });
  return static_cast<std::size_t>(it - sweep.points.begin());
}

double lateral_range(const PenPath& path) {
  const auto [lo, hi] = std::minmax_element(path.points.begin(), path.points.end(),
                                            [](const PenPoint& a, const PenPoint& b) { return a.y < b.y; });
  return hi->y - lo->y;
}

constexpr double kDeg = M_PI / 180.0;
// m: the shortest step of Figure 6's trend in BopBop; below it, at 0.05 m, the trend is not
// reproduced (docs/results.md, Figure 6).
constexpr double kFigure6From = 0.06;

TEST(FigureStudy, EveryGridPointHasAPeriodicGaitAndEveryPenValueAPath) {
  const FigureStudy& s = study();
  for (const SweepResult& r : s.infeasible)
    ADD_FAILURE() << "T = " << r.gait.step_period << ", L = " << r.gait.step_length << ": " << r.error_message;
  EXPECT_EQ(s.by_period.points.size(), 29u);  // 0.5 to 1.2 s by 0.025 s, both ends: the whole accepted range
  EXPECT_EQ(s.by_length.points.size(), 31u);  // 0.05 to 0.34 m by 0.01 m, and 0.204 m
  EXPECT_EQ(s.by_period.paths.size(), 6u);    // the pen paths of Figure 4: 0.5, 0.6, 0.75, 0.9, 1.05, 1.2 s
  EXPECT_EQ(s.by_length.paths.size(), 5u);    // of Figure 6: 0.06, 0.13, 0.204, 0.27, 0.34 m
}

// The drawn paths: the second step must continue the first (the mirror onto the left foot,
// advanced by L), and the two steps must end where a third would begin.
TEST(FigureStudy, PenPathsChainTwoMirroredSteps) {
  for (const Sweep* sweep : {&study().by_period, &study().by_length}) {
    for (const PenPath& path : sweep->paths) {
      const std::vector<PenPoint>& p = path.points;
      const std::size_t n = (p.size() + 1) / 2;  // samples of one step; the boundary sample is shared
      ASSERT_NEAR(p[n - 1].phase, 1.0, 1e-12);
      const auto gap = [&p](std::size_t k) { return std::hypot(p[k + 1].x - p[k].x, p[k + 1].y - p[k].y); };
      EXPECT_LT(gap(n - 1), 2.0 * gap(n - 2) + 1e-6)
          << "a jump at the step boundary, L = " << path.gait.step_length << ", T = " << path.gait.step_period;
      EXPECT_NEAR(p.back().x - p.front().x, 2 * path.gait.step_length, 1e-6);
      EXPECT_NEAR(p.back().y, p.front().y, 1e-6);
      EXPECT_NEAR(p[n - 1].y, -p.front().y, 1e-6);  // the mirror image about the walking line
    }
  }
}

// Paper, Figure 4: the longer the step period, the further the trunk moves sideways. Holds.
TEST(Figure4, TheLongerTheStepPeriodTheFurtherTheTrunkMovesSideways) {
  const Sweep& s = study().by_period;
  EXPECT_TRUE(moves(s, period, lateral_excursion, +1));
  for (std::size_t i = 1; i < s.paths.size(); ++i)
    EXPECT_GT(lateral_range(s.paths[i]), lateral_range(s.paths[i - 1]))
        << "drawn path at T = " << s.paths[i].gait.step_period;
  // Not a marginal effect: the excursion more than doubles over the accepted periods.
  EXPECT_GT(lateral_excursion(s.points.back()), 2.0 * lateral_excursion(s.points.front()));
}

// Paper, Figure 5: the slower the step, the less power it takes. Holds.
TEST(Figure5, SlowerStepsTakeLessPower) { EXPECT_TRUE(moves(study().by_period, period, power, -1)); }

// Paper, Figure 5: ... but the energy per metre increases. BopBop: from its minimum, just below
// the reference period, up to the slowest step.
TEST(Figure5, EnergyPerMetreRisesWithPeriodFromItsMinimumNearTheReference) {
  const Sweep& s = study().by_period;
  const std::size_t min = index_of_min(s, energy_per_metre);
  EXPECT_GE(period(s.points[min]), 0.65);  // s: it is at 0.725 s today (docs/results.md)
  EXPECT_LE(period(s.points[min]), GaitParameters{}.step_period);
  EXPECT_TRUE(moves(s, period, energy_per_metre, +1, min, s.points.size() - 1));
}

// Not reproduced below the minimum: faster steps cost more energy per metre too, because the
// legs' inertial work grows faster than the distance shrinks.
TEST(Figure5, EnergyPerMetreFallsWithPeriodBelowItsMinimum) {
  const Sweep& s = study().by_period;
  const std::size_t min = index_of_min(s, energy_per_metre);
  EXPECT_GE(min, 4u) << "the minimum is no longer inside the grid";  // at or past 0.5 + 4 * 0.025 = 0.6 s
  EXPECT_TRUE(moves(s, period, energy_per_metre, -1, 0, min));
}

// The physics behind the U: the balance (waist) energy per metre rises with period, as the
// paper says, while the legs' falls.
TEST(Figure5, BalanceEnergyRisesAndLegEnergyFallsWithPeriod) {
  const Sweep& s = study().by_period;
  EXPECT_TRUE(moves(s, period, waist_energy, +1));
  EXPECT_TRUE(moves(s, period, leg_energy, -1));
}

// Paper, Figure 6: the longer the step, the more the trunk moves back and forth. Holds from
// 0.06 m up.
TEST(Figure6, LongerStepsMoveTheTrunkMoreBackAndForth) {
  const Sweep& s = study().by_length;
  const std::size_t from = index_at(s, length, kFigure6From);
  EXPECT_TRUE(moves(s, length, fore_aft_excursion, +1, from, s.points.size() - 1));
  // Not a marginal effect: 69.5 mm at 0.34 m against 5.6 mm at 0.06 m (docs/results.md).
  EXPECT_GT(fore_aft_excursion(s.points.back()), 5.0 * fore_aft_excursion(s.points[from]));
}

// Not reproduced at the shortest steps: the ZMP still travels 55 mm from heel to toe whatever
// L, so the trunk keeps a few millimetres of fore-aft motion, and it is larger at 0.05 m than
// at 0.06 m.
TEST(Figure6, TheShortestStepsKeepAFloorOfForeAftMotion) {
  const Sweep& s = study().by_length;
  const std::size_t from = index_at(s, length, kFigure6From);
  EXPECT_GT(fore_aft_excursion(s.points.front()), fore_aft_excursion(s.points[from]));
  // m: the floor, 5.6 mm at its lowest (0.06 m) today.
  for (const StudyPoint& p : s.points) EXPECT_GT(fore_aft_excursion(p), 0.004) << "L = " << length(p);
}

// Why: the paper's table moves the ZMP 55 mm from heel to toe whatever L. With the ZMP held at
// the foot centre instead, the excursion shrinks down to the shortest step, and it is larger
// at the reference step: the table's travel follows the body's advance there and spares the
// trunk part of its fore-aft motion, while at 0.05 m it is more travel than the step needs.
TEST(Figure6, WithTheZmpAtTheFootCentreTheShortestStepsFollowTheTrend) {
  GaitParameters gait;
  gait.zmp_schedule = {{1.0, 0.0, 0.0}};
  const auto excursion = [&gait](double step_length) {
    gait.step_length = step_length;
    return solve_gait(robot().model, robot().human, gait).summary.pen_forward_excursion;
  };
  EXPECT_LT(excursion(0.05), excursion(kFigure6From));
  const Sweep& s = study().by_length;
  const double reference = GaitParameters{}.step_length;  // 0.204 m
  EXPECT_GT(excursion(reference), fore_aft_excursion(s.points[index_at(s, length, reference)]));
}

// Paper, Figure 7: the larger the step, the greater the power. Holds.
TEST(Figure7, LargerStepsTakeMorePower) { EXPECT_TRUE(moves(study().by_length, length, power, +1)); }

// Not reproduced: the paper's turnover past 0.270 m. BopBop's power keeps rising, and faster,
// up to the longest step accepted.
TEST(Figure7, PowerDoesNotTurnOverPast0270m) {
  const Sweep& s = study().by_length;
  const std::size_t at_0270 = index_at(s, length, kPaperTurnoverLength);
  EXPECT_TRUE(moves(s, length, power, +1, at_0270, s.points.size() - 1));
  EXPECT_GT(power(s.points.back()), 1.3 * power(s.points[at_0270]));
}

// Not reproduced: the paper's 45 degree mean trunk inclination at 0.270 m. BopBop's trunk leans
// about 11 degrees, mostly sideways, and hardly changes with step length.
TEST(Figure7, TrunkInclinationStaysFarFrom45DegreesAndNearlyConstant) {
  const Sweep& s = study().by_length;
  EXPECT_LT(inclination(s.points[index_at(s, length, kPaperTurnoverLength)]), 15.0 * kDeg);
  const auto [lo, hi] =
      std::minmax_element(s.points.begin(), s.points.end(),
                          [](const StudyPoint& a, const StudyPoint& b) { return inclination(a) < inclination(b); });
  EXPECT_LT(inclination(*hi) - inclination(*lo), 3.0 * kDeg);
  for (const StudyPoint& p : s.points)
    EXPECT_LT(std::abs(p.summary.trunk_pitch_mean), 5.0 * kDeg) << "L = " << length(p);
}

// The verdicts `bopbop figures` prints and docs/results.md reports, in the paper's order.
TEST(Claims, VerdictsAreThoseDocsResultsReports) {
  const std::vector<Claim> claims = read_claims(study());
  const std::vector<Verdict> expected = {Verdict::holds,  Verdict::holds, Verdict::partly,
                                         Verdict::partly, Verdict::holds, Verdict::not_reproduced};
  ASSERT_EQ(claims.size(), expected.size());
  for (std::size_t i = 0; i < claims.size(); ++i)
    EXPECT_EQ(claims[i].verdict, expected[i]) << "Figure " << claims[i].figure << ": " << claims[i].bopbop;
}

}  // namespace
}  // namespace bopbop::study
