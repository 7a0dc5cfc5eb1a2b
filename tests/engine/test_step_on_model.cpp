// The prescribed step on the real body: the leg motion's angles put through the URDF model's
// support trees (3-D forward kinematics, not the planar one the leg motion was built with), and
// the trunk's flow making no heap allocation.
#include "engine/kinematics.hpp"
#include "engine/newton_euler.hpp"
#include "engine/offline_stage.hpp"
#include "engine/periodic_gait.hpp"
#include "malloc_counter.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>

using namespace bopbop;

namespace {

using test_support::robot;

// World pose of every URDF link for support `side` at time t of the step, the support sole
// centre at `origin`, the trunk at waist angles qx.
std::map<int, Pose> link_poses(Side side, const LegMotion& legs, double t, const Vec2& qx, const Vec3& origin) {
  const SupportTree& tree = robot().model.support_tree(side);
  TrunkSystem system(tree, legs, GaitParameters{}.zmp_schedule);
  VecN q, qd, qdd;
  system.tree_state(t, qx, Vec2::Zero(), Vec2::Zero(), q, qd, qdd);
  TreeKinematics kin;
  link_frames(tree, q, kin);
  std::map<int, Pose> poses;
  for (int j = 0; j < kDof; ++j) {
    if (tree.body[j].link < 0) continue;
    Pose p = link_pose(tree, kin, j);
    p.translation() += origin;
    poses[tree.body[j].link] = p;
  }
  return poses;
}

Vec3 sole_centre(const std::map<int, Pose>& poses, Side foot) {
  return poses.at(robot().model.foot[static_cast<int>(foot)]) * robot().model.sole.centre;
}

double pose_distance(const Pose& a, const Pose& b) {
  return std::max((a.translation() - b.translation()).norm(), (a.linear() - b.linear()).cwiseAbs().maxCoeff());
}

struct Gait {
  double length, period;
};
class StepOnModel : public ::testing::TestWithParam<Gait> {};

}  // namespace

TEST_P(StepOnModel, SwingFootLiftsOffAndLandsFlatOneStepAheadAtRest) {
  const auto [L, T] = GetParam();
  const LegMotion legs(robot().model.leg, robot().human, L, T);
  const double w = robot().model.leg.hip_width;
  const Side support = Side::right, swing = Side::left;
  const double eps = 1e-6;  // s: the one-sided difference's step
  for (double t : {0.0, T}) {
    const auto poses = link_poses(support, legs, t, Vec2::Zero(), Vec3::Zero());
    const Vec3 expected(t == 0.0 ? -L : L, w, 0.0);  // the left foot is at +y, the hip width away
    EXPECT_LT((sole_centre(poses, swing) - expected).norm(), 1e-9) << "t " << t;
    EXPECT_LT((poses.at(robot().model.foot[1]).linear() - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-9);
    const double t_near = t == 0.0 ? eps : T - eps;  // one-sided difference: at rest
    const Vec3 moved = sole_centre(link_poses(support, legs, t_near, Vec2::Zero(), Vec3::Zero()), swing);
    EXPECT_LT((moved - expected).norm() / eps, 1e-4) << "t " << t;
  }
  for (int k = 1; k < 100; ++k) {  // 99 times inside the step: clearance, and the support foot and pelvis as prescribed
    const double t = T * k / 100.0;
    const auto poses = link_poses(support, legs, t, Vec2::Zero(), Vec3::Zero());
    EXPECT_GT(sole_centre(poses, swing).z(), 0.0) << "t " << t;
    EXPECT_LT(sole_centre(poses, support).norm(), 1e-12);
    EXPECT_LT((poses.at(robot().model.pelvis).linear() - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-9);
    const PathPoint p = legs.pelvis(t);
    EXPECT_LT((poses.at(robot().model.pelvis).translation() - Vec3(p.x, w / 2, p.z)).norm(), 1e-9);
  }
}

TEST_P(StepOnModel, StepsChainWithTheLegsSwapped) {
  // Every link where it was: the end of a right-support step (support sole at the origin) is
  // the start of the left-support step whose sole is the landed one, at (L, w, 0). The waist
  // angles are the same physical joint angles on both sides of the boundary; it is the periodic
  // gait that makes them W times the step's initial ones (equation 11).
  const auto [L, T] = GetParam();
  const LegMotion legs(robot().model.leg, robot().human, L, T);
  const Vec2 qx(0.05, -0.1);  // rad: any waist angles, not zero
  const auto end = link_poses(Side::right, legs, T, qx, Vec3::Zero());
  const auto next = link_poses(Side::left, legs, 0.0, qx, Vec3(L, robot().model.leg.hip_width, 0));
  ASSERT_EQ(end.size(), next.size());
  for (const auto& [link, pose] : end)
    EXPECT_LT(pose_distance(pose, next.at(link)), 1e-9) << robot().model.links[static_cast<std::size_t>(link)].name;
}

// The reference gait and others across GaitParameters' ranges (0.05 to 0.34 m, 0.5 to 1.2 s), the
// longest step and the shortest period among them.
INSTANTIATE_TEST_SUITE_P(Gaits, StepOnModel,
                         ::testing::Values(Gait{0.204, 0.75}, Gait{0.10, 0.5}, Gait{0.30, 1.1}, Gait{0.34, 0.6}),
                         [](const auto& p) {
                           return "L" + std::to_string(static_cast<int>(p.param.length * 1000)) + "mm_T" +
                                  std::to_string(static_cast<int>(p.param.period * 1000)) + "ms";
                         });

TEST(TrunkFlow, IntegratingTheSemiInverseSystemAllocatesNothing) {
  if (!test::kCanCountMallocs) GTEST_SKIP() << "malloc cannot be counted here";
  const GaitParameters gait;
  const Solution sol = solve_gait(robot().model, robot().human, gait);
  const LegMotion legs(robot().model.leg, robot().human, gait.step_length, gait.step_period);
  TrunkSystem system(robot().model.support_tree(Side::right), legs, gait.zmp_schedule);
  StepFlow flow(system, gait.step_period, ShootingSettings{}.integration);
  Vec4 z = sol.initial_state;
  Mat4 M;
  const long before = test::malloc_count();
  ASSERT_TRUE(flow.advance(0.0, gait.step_period, z));
  z = sol.initial_state;
  ASSERT_TRUE(flow.advance_with_sensitivity(0.0, gait.step_period, z, M, 1e-6));
  EXPECT_EQ(test::malloc_count() - before, 0);
  EXPECT_LT((z - mirror(sol.initial_state)).lpNorm<Eigen::Infinity>(), 1e-8);  // it is the periodic gait
}

namespace {

// q̈x such that the Newton-Euler floor wrench has no horizontal moment about p (equation 9 by the
// independent formulation): that moment is affine in q̈x, so three passes (q̈x = 0, e_1, e_2) give it.
Vec2 waist_accelerations_by_newton_euler(const SupportTree& tree, const TrunkSystem& system, double t, const Vec2& qx,
                                         const Vec2& qxd) {
  VecN q, qd, qdd;
  system.tree_state(t, qx, qxd, Vec2::Zero(), q, qd, qdd);
  const Vec3& p = system.zmp_at(t);
  NewtonEulerData d;
  const auto moment_about_p = [&](const VecN& accelerations) {
    inverse_dynamics(tree, q, qd, accelerations, d);
    return Vec2((d.floor_wrench.head<3>() - p.cross(Vec3(d.floor_wrench.tail<3>()))).head<2>());
  };
  const Vec2 n0 = moment_about_p(qdd);
  Mat2 A;
  for (int j = 0; j < 2; ++j) {
    VecN unit = qdd;
    unit[kCompensating[j]] = 1.0;
    A.col(j) = moment_about_p(unit) - n0;
  }
  return -A.inverse() * n0;
}

}  // namespace

TEST(TrunkFlow, RightHandSideEqualsTheZmpConditionByNewtonEuler) {
  // The trunk system's q̈x against the independent formulation, at instants across the step and
  // trunk states of walking magnitudes, each instant visited by several states in a row (as the
  // perturbed copies of a sensitivity bundle do) and instants revisited out of order.
  for (Side side : {Side::right, Side::left}) {
    const GaitParameters gait;
    const LegMotion legs(robot().model.leg, robot().human, gait.step_length, gait.step_period);
    const SupportTree& tree = robot().model.support_tree(side);
    TrunkSystem system(tree, legs, gait.zmp_schedule);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> angle(-0.4, 0.4), rate(-2.0, 2.0), phase(0.0, 1.0);
    for (int trial = 0; trial < 40; ++trial) {
      const double t = trial % 5 == 4 ? 0.1 * gait.step_period : phase(rng) * gait.step_period;
      for (int copy = 0; copy < 3; ++copy) {
        const Vec2 qx(angle(rng), angle(rng)), qxd(rate(rng), rate(rng));
        Vec2 qxdd;
        ASSERT_TRUE(system(t, qx, qxd, qxdd)) << system.failure();
        const Vec2 expected = waist_accelerations_by_newton_euler(tree, system, t, qx, qxd);
        // rad/s^2: the two formulations agree to about 1e-13 relative (they round differently).
        EXPECT_LT((qxdd - expected).cwiseAbs().maxCoeff(), 1e-11 * (1.0 + expected.cwiseAbs().maxCoeff()))
            << side_name(side) << " t " << t << " copy " << copy;
      }
    }
  }
}

TEST(TrunkFlow, ARememberedInstantGivesTheRightHandSideOfAFreshOne) {
  // TrunkSystem keeps the legs' part of the instants it has seen (kRememberedInstants slots, each
  // instant overwriting the one in its slot): whether an instant is recalled or computed again,
  // q̈x must be exactly what a system that never saw it gives. 3 laps of more instants than slots,
  // so that later laps meet both recalled and overwritten ones.
  const GaitParameters gait;
  const LegMotion legs(robot().model.leg, robot().human, gait.step_length, gait.step_period);
  const SupportTree& tree = robot().model.support_tree(Side::right);
  TrunkSystem seen(tree, legs, gait.zmp_schedule);
  constexpr int kInstants = TrunkSystem::kRememberedInstants + 500;
  const Vec2 qxd(0.3, -0.2);
  for (int lap = 0; lap < 3; ++lap) {
    for (int k = 0; k < kInstants; ++k) {
      const double t = gait.step_period * k / kInstants;
      const Vec2 qx(0.05 * lap, -0.02 * lap);  // another trunk state each lap: only the legs' part is kept
      Vec2 remembered, fresh;
      ASSERT_TRUE(seen(t, qx, qxd, remembered)) << seen.failure();
      TrunkSystem unseen(tree, legs, gait.zmp_schedule);
      ASSERT_TRUE(unseen(t, qx, qxd, fresh)) << unseen.failure();
      ASSERT_EQ(remembered, fresh) << "lap " << lap << " t " << t;
    }
  }
  EXPECT_GT(seen.legs_reused(), 0) << "later laps should recall some instants";
}
