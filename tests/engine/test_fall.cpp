// Falls (engine/fall.hpp): the words a person reads, and the fall itself checked from the poses it
// gives: kinetic energy from finite differences of the links' poses plus potential energy is
// conserved while the robot turns over the edge, the edge stays on the ground, the robot goes the
// way the words say, and it comes to lie with a part on the ground.
#include "engine/fall.hpp"
#include "engine/motion_coordinator.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace bopbop;

namespace {

using test_support::model;
using test_support::robot;

const FlatGround kGround;

// The four corners of a flat sole centred at (x, y) on the ground: front-left, front-right,
// back-right, back-left, as MotionCoordinator::sole_corners gives them.
SoleCorners flat_sole(double x, double y) {
  const double a = 0.5 * model().sole.length, b = 0.5 * model().sole.width;
  return {Vec3(x + a, y + b, 0), Vec3(x + a, y - b, 0), Vec3(x - a, y - b, 0), Vec3(x - a, y + b, 0)};
}

TEST(FallWords, SayWhichFootWhichWayAndHowFarPastWhichEdge) {
  const double a = 0.5 * model().sole.length, b = 0.5 * model().sole.width;
  constexpr double kPast = 0.0025;  // m beyond the edge
  const struct {
    Side foot;
    Vec2 zmp;
    const char *edge, *direction;
  } cases[] = {
      {Side::right, Vec2(0.0, -b - kPast), "outer edge", "to its right"},
      {Side::right, Vec2(0.0, b + kPast), "inner edge", "to its left"},
      {Side::left, Vec2(0.0, b + kPast), "outer edge", "to its left"},
      {Side::left, Vec2(0.01, -b - kPast), "inner edge", "to its right"},
      {Side::right, Vec2(a + kPast, 0.01), "toe", "forwards"},
      {Side::left, Vec2(-a - kPast, 0.0), "heel", "backwards"},
  };
  for (const auto& c : cases) {
    const Fall f = zmp_fall(c.foot, c.zmp, model().sole, flat_sole(0, 0), 3.42);
    EXPECT_EQ(f.cause, Fall::Cause::zmp_left_sole);
    EXPECT_EQ(f.edge, c.edge);
    EXPECT_EQ(f.direction, c.direction);
    EXPECT_NEAR(f.beyond, kPast, 1e-12);
    EXPECT_EQ(f.message, std::string("BopBop fell ") + c.direction + ": the ZMP left the " + side_name(c.foot) +
                             " sole across its " + c.edge + ", 2.5 mm beyond it at t = 3.42 s");
  }
}

// Kinetic energy of the links from two sets of poses dt apart (central differences about the
// middle one): sum of (1/2) m v^2 + (1/2) w^T J w.
double kinetic_energy(const std::vector<Pose>& before, const std::vector<Pose>& after, double dt) {
  double energy = 0.0;
  for (std::size_t l = 0; l < before.size(); ++l) {
    const Inertia& in = model().links[l].inertia;
    const Vec3 v = (after[l] * in.com - before[l] * in.com) / dt;
    const Eigen::AngleAxisd turn(after[l].linear() * before[l].linear().transpose());
    const Vec3 w = turn.angle() / dt * turn.axis();
    const Mat3 R = after[l].linear();
    energy += 0.5 * in.mass * v.squaredNorm() + 0.5 * w.dot(R * in.rotational * R.transpose() * w);
  }
  return energy;
}

TEST(Topple, ConservesEnergyKeepsItsEdgeOnTheGroundAndComesToLie) {
  MotionCoordinator walk(model(), kGround,
                         std::make_shared<const Solution>(solve_gait(model(), robot().human, GaitParameters{})));
  while (walk.time() < 0.3) walk.cycle();  // mid-step on the right foot
  std::vector<Pose> poses;
  walk.world_poses(poses);
  const SoleCorners corners = walk.sole_corners(Side::right);
  const SoleEdge edge = edge_towards(corners, Side::right, Vec2(0.0, -1.0), model().sole);  // its outer edge
  Topple topple(model(), kGround, poses, edge, Side::right);
  constexpr double dt = 1e-3;  // s, the motion rate's cycle
  std::vector<std::vector<Pose>> history(1);
  topple.poses(history[0]);
  std::vector<double> height{topple.com().z()};
  bool falling = true;
  while (falling) {
    falling = topple.advance(dt);
    history.emplace_back();
    topple.poses(history.back());
    height.push_back(topple.com().z());
  }
  ASSERT_TRUE(topple.lying());
  ASSERT_GT(history.size(), 100u);  // it takes a while to fall: not stopped at once
  double mass = 0.0;
  for (const Link& link : model().links) mass += link.inertia.mass;
  const double e0 = mass * kGravity * height[1] + kinetic_energy(history[0], history[2], 2 * dt);
  double worst = 0.0;
  for (std::size_t k = 1; k + 1 < history.size(); ++k) {
    const double e = mass * kGravity * height[k] + kinetic_energy(history[k - 1], history[k + 1], 2 * dt);
    worst = std::max(worst, std::abs(e - e0));
  }
  const double drop = mass * kGravity * (height.front() - height.back());
  EXPECT_GT(drop, 10.0);          // J: it fell, not just leaned
  EXPECT_LT(worst, 0.01 * drop);  // a percent of the energy it turned into motion (Euler at 1 ms)
  // It went to its right, the edge stayed where it was, and a part now touches the ground.
  EXPECT_LT(topple.com().y(), poses[0].translation().y() - 0.1);
  for (const Vec3& end : {edge.from, edge.to}) {
    const Vec3 now = history.back()[model().foot[0]] * (poses[model().foot[0]].inverse() * end);
    EXPECT_LT((now - end).norm(), 1e-9);
  }
  double lowest = INFINITY;
  for (std::size_t l = 0; l < poses.size(); ++l) {
    if (static_cast<int>(l) == model().foot[0]) continue;
    for (const Box& box : model().links[l].visuals)
      for (int c = 0; c < 8; ++c) {
        const Vec3 local(((c & 1) ? 0.5 : -0.5) * box.size.x(), ((c & 2) ? 0.5 : -0.5) * box.size.y(),
                         ((c & 4) ? 0.5 : -0.5) * box.size.z());
        lowest = std::min(lowest, (history.back()[l] * (box.origin * local)).z());
      }
  }
  EXPECT_LE(lowest, 0.0);
  EXPECT_GT(lowest, -0.02);  // m: it stopped when it met the ground, within a cycle's travel
}

}  // namespace
