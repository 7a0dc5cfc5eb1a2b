// Gait changes (engine/gait_change.hpp) as the server makes them: a snapshot of the Director's
// walk, the plan tried ahead on it, then the plan posted to the Director and the real loop ticked
// on. Every change between two gaits of a 4 x 4 grid over the accepted ranges, both ways (240),
// either arrives and walks 10 steps of the new gait, or is refused before it starts: no accepted
// change tips. The continuation itself: parts no larger than the settings allow, every
// intermediate a valid gait.
#include "engine/gait_change.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <future>

using namespace bopbop;

namespace {

using test_support::model;
using test_support::robot;

constexpr int kGrid = 4;                // periods by lengths
constexpr int kStepsBefore = 2;         // walked on the first gait before the change
constexpr int kStepsAfterArrival = 10;  // walked on the new gait after it arrived

// The grid's gaits, corners included: the accepted ranges' ends.
GaitParameters grid_gait(int index) {
  GaitParameters g;
  const Range& T = GaitParameters::kPeriod;
  const Range& L = GaitParameters::kLength;
  const int row = index / kGrid, column = index % kGrid;  // the period's and the length's place
  g.step_period = T.min + (T.max - T.min) * row / (kGrid - 1.0);
  g.step_length = L.min + (L.max - L.min) * column / (kGrid - 1.0);
  return g;
}

const std::vector<std::shared_ptr<const Solution>>& grid() {
  static const auto gaits = [] {
    std::vector<std::shared_ptr<const Solution>> out;
    out.reserve(kGrid * kGrid);
    for (int i = 0; i < kGrid * kGrid; ++i)
      out.push_back(std::make_shared<const Solution>(solve_gait(model(), robot().human, grid_gait(i))));
    return out;
  }();
  return gaits;
}

// The walk as the server sees it: a snapshot taken through the mailbox, fulfilled by the next tick.
Snapshot snapshot_of(Director& director) {
  Command command;
  command.kind = Command::snapshot;
  command.snapshot_of = std::make_shared<std::promise<Snapshot>>();
  std::future<Snapshot> future = command.snapshot_of->get_future();
  director.post(command);
  director.tick();
  return future.get();
}

class FromGridGait : public ::testing::TestWithParam<int> {};
INSTANTIATE_TEST_SUITE_P(Grid, FromGridGait, ::testing::Range(0, kGrid* kGrid));

TEST_P(FromGridGait, EveryChangeArrivesAndWalksOnOrIsRefusedBeforeItStarts) {
  const int from = GetParam();
  int refused = 0;
  for (int to = 0; to < kGrid * kGrid; ++to) {
    if (to == from) continue;
    Director director(robot(), grid()[from]);
    const Frame* f = &director.tick();
    while (f->step < kStepsBefore) f = &director.tick();
    ASSERT_FALSE(f->tipping) << "gait " << from << " walks on its own";
    const Snapshot now = snapshot_of(director);
    const GaitChange change = plan_gait_change(robot(), now, grid()[to]);
    if (!change.walkable) {
      ++refused;
      EXPECT_FALSE(change.reason.empty());
      continue;
    }
    Command command;
    command.kind = Command::set_gait;
    command.plan = change.plan;
    director.post(command);
    const long arrival = director.status().step + static_cast<long>(change.plan.size()) + 1;
    while (f->step < arrival + kStepsAfterArrival && !f->tipping) f = &director.tick();
    ASSERT_FALSE(f->tipping) << "the accepted change from gait " << from << " to " << to
                             << " tipped: " << director.status().tipping_reason;
    EXPECT_EQ(director.status().gait, grid()[to]);
  }
  RecordProperty("refused", refused);
  std::printf("from gait %d (T %.3f s, L %.3f m): %d of %d changes refused\n", from, grid_gait(from).step_period,
              grid_gait(from).step_length, refused, kGrid * kGrid - 1);
}

TEST(Continuation, MovesInPartsNoLargerThanTheSettingsAllowThroughValidGaits) {
  GaitParameters from, to;
  to.step_period = 1.2;
  to.step_length = 0.1;
  to.zmp_schedule = {{0.3, -0.03, 0.005}, {0.6, 0.01, 0.0}, {1.0, 0.05, -0.005}};
  const GaitChangeSettings settings;
  const std::vector<GaitParameters> path = continuation(from, to, settings);
  ASSERT_GE(path.size(), 9u);  // (1.2 - 0.75) / 0.05 parts of the period at least
  GaitParameters previous = from;
  for (const GaitParameters& g : path) {
    EXPECT_NO_THROW(validate(g, model().sole));
    EXPECT_LE(std::abs(g.step_period - previous.step_period), settings.period_step + 1e-12);
    EXPECT_LE(std::abs(g.step_length - previous.step_length), settings.length_step + 1e-12);
    for (std::size_t i = 0; i < g.zmp_schedule.size(); ++i) {
      EXPECT_LE(std::abs(g.zmp_schedule[i].x - previous.zmp_schedule[i].x), settings.zmp_step + 1e-12);
      EXPECT_LE(std::abs(g.zmp_schedule[i].y - previous.zmp_schedule[i].y), settings.zmp_step + 1e-12);
    }
    previous = g;
  }
  EXPECT_EQ(path.back().step_period, to.step_period);  // it ends exactly on the new gait
  EXPECT_EQ(path.back().zmp_schedule.back().x, to.zmp_schedule.back().x);
}

TEST(Continuation, SchedulesOfOtherLengthsSwitchHalfWay) {
  GaitParameters from, to;
  to.step_length = 0.3;
  to.zmp_schedule = {{1.0, 0.01, 0.0}};
  const std::vector<GaitParameters> path = continuation(from, to, GaitChangeSettings{});
  for (std::size_t k = 0; k < path.size(); ++k)
    EXPECT_EQ(path[k].zmp_schedule.size(), 2 * (k + 1) <= path.size() ? from.zmp_schedule.size() : 1u) << k;
}

// A change in one part between gaits far apart (the one-boundary blend of before) that walked
// ahead would fall is refused, and the live walk goes on untouched.
TEST(GaitChange, OneThatWouldFallIsRefusedAndTheWalkGoesOn) {
  constexpr int kBrisk = kGrid - 1, kSlow = kGrid * kGrid - 1;  // 0.5 s and 1.2 s, both 0.34 m
  Director director(robot(), grid()[kBrisk]);
  const Frame* f = &director.tick();
  while (f->step < kStepsBefore) f = &director.tick();
  GaitChangeSettings at_once;
  at_once.period_step = at_once.length_step = at_once.zmp_step = 10.0;
  const GaitChange change = plan_gait_change(robot(), snapshot_of(director), grid()[kSlow], at_once);
  ASSERT_FALSE(change.walkable);
  EXPECT_EQ(change.plan.size(), 1u);
  EXPECT_NE(change.reason.find("BopBop fell"), std::string::npos) << change.reason;
  EXPECT_EQ(director.status().next, nullptr);  // nothing was posted
  const long step = director.status().step;
  while (f->step < step + 4 && !f->tipping) f = &director.tick();
  EXPECT_FALSE(f->tipping);
  EXPECT_EQ(director.status().gait, grid()[kBrisk]);
}

}  // namespace
