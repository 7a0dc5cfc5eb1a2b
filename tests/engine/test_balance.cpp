// The balance controller (engine/balance.hpp), checked from outside it: the ZMP its torques give,
// recomputed by the independent Newton-Euler pass from the accelerations the forward dynamics make
// of them; a push it does not know, cancelled from the next sample; the margin it keeps; and the
// page's default push recovered at every phase of the step, both ways.
#include "engine/balance.hpp"
#include "engine/director.hpp"
#include "engine/newton_euler.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace bopbop;

namespace {

using test_support::model;
using test_support::robot;

const FlatGround kGround;

const std::shared_ptr<const Solution>& reference_gait() {
  static const auto g = std::make_shared<const Solution>(solve_gait(model(), robot().human, GaitParameters{}));
  return g;
}

// Tree-order q, q̇ of an actuated state, the held foot flat.
void tree_state(const SupportTree& tree, const VecA& qa, const VecA& qda, VecN& q, VecN& qd) {
  q.setZero();
  qd.setZero();
  for (int j = 0; j < kActuated; ++j) {
    q[tree.dof_of[j]] = qa[j];
    qd[tree.dof_of[j]] = qda[j];
  }
}

TEST(BalanceController, TheZmpOfItsTorquesIsTheOneItCommandsByNewtonEuler) {
  const Nominal nominal(reference_gait());
  const SupportTree& tree = model().support_tree(Side::right);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr double kAngleError = 0.02, kRateError = 0.2;  // rad, rad/s off the nominal
  for (int trial = 0; trial < 20; ++trial) {
    const int segment = trial % nominal.segments();
    const double t = 0.5 * ((segment ? nominal.segment_end(segment - 1) : 0.0) + nominal.segment_end(segment));
    NominalPoint ref;
    nominal.at(t, segment, Side::right, ref);
    VecA q = ref.q, qd = ref.qd;
    for (int j = 0; j < kActuated; ++j) {
      q[j] += kAngleError * u(rng);
      qd[j] += kRateError * u(rng);
    }
    VecN qt, qdt, qdd;
    tree_state(tree, q, qd, qt, qdt);
    ForwardDynamicsData d;
    ASSERT_TRUE(held_foot_dynamics(tree, qt, qdt, ExternalForce{}, d));
    BalanceCommand command;
    ASSERT_TRUE(balance_command(tree, d, model().sole, ref, q, qd, BalanceSensing{}, BalanceGains{}, command));
    ASSERT_TRUE(held_foot_accelerations(tree, command.torque, d, qdd));
    EXPECT_LT((actuated(tree, qdd) - command.qdd).cwiseAbs().maxCoeff(), 1e-8);  // rad/s^2: it gets what it asks
    NewtonEulerData rnea;
    const VecTree tau = inverse_dynamics(tree, qt, qdt, qdd, rnea);
    EXPECT_LT((actuated(tree, tau) - command.torque).cwiseAbs().maxCoeff(), 1e-8);                          // N m
    EXPECT_LT((zmp_from_floor_wrench(rnea.floor_wrench) - command.zmp).norm(), 1e-9) << "trial " << trial;  // m
    EXPECT_TRUE(model().sole.contains(command.zmp.x(), command.zmp.y(), BalanceGains{}.sole_margin - 1e-12));
  }
}

TEST(BalanceController, KeepsTheZmpAtItsMarginWhenTheTrunkIsFarOff) {
  const Nominal nominal(reference_gait());
  NominalPoint ref;
  nominal.at(0.3, 1, Side::right, ref);
  const SupportTree& tree = model().support_tree(Side::right);
  for (const double roll : {-0.4, 0.4}) {  // rad off the reference: a trunk far to one side
    VecA q = ref.q;
    q[waist_roll] += roll;
    VecN qt, qdt;
    tree_state(tree, q, ref.qd, qt, qdt);
    ForwardDynamicsData d;
    ASSERT_TRUE(held_foot_dynamics(tree, qt, qdt, ExternalForce{}, d));
    BalanceCommand command;
    const BalanceGains gains;
    ASSERT_TRUE(balance_command(tree, d, model().sole, ref, q, ref.qd, BalanceSensing{}, gains, command));
    EXPECT_TRUE(command.saturated);
    EXPECT_NEAR(std::abs(command.zmp.y()), 0.5 * model().sole.width - gains.sole_margin, 1e-12);  // m: at the margin
  }
}

TEST(BalanceController, CancelsAPushItDoesNotKnowFromTheNextSampleOn) {
  MotionCoordinator m(model(), kGround, reference_gait());
  while (m.time() < 1.0 - 1e-9) m.cycle();
  constexpr double kPush = 20.0;  // N sideways: unknown to the controller, felt at the sole
  m.push(Vec3(0.0, kPush, 0.0), 0.1);
  double worst = 0.0;
  for (int k = 0; k < 90; ++k) {  // within the push's 0.1 s at 1 kHz
    m.cycle();
    worst = std::max(worst, (m.zmp() - m.commanded_zmp()).norm());
  }
  ASSERT_FALSE(m.fallen()) << m.reason();
  EXPECT_LT(worst, 1e-3);  // m: sensed where commanded (the push's own share of the ZMP: 50 mm)
}

// The page's default push (web/index.html): 10 N sideways for 0.1 s, at 16 phases of the third
// step, to the robot's left and to its right; four steps later it walks on the gait.
constexpr double kDefaultPush = 10.0, kPushDuration = 0.1;  // N, s
constexpr int kPhases = 16;

class DefaultPush : public ::testing::TestWithParam<std::tuple<int, double>> {};
INSTANTIATE_TEST_SUITE_P(Phases, DefaultPush,
                         ::testing::Combine(::testing::Range(0, kPhases), ::testing::Values(-1.0, 1.0)),
                         [](const auto& info) {
                           return "phase" + std::to_string(std::get<0>(info.param)) +
                                  (std::get<1>(info.param) > 0 ? "_left" : "_right");
                         });

TEST_P(DefaultPush, IsRecoveredAtEveryPhaseOfTheStep) {
  const auto [phase_index, direction] = GetParam();
  Director director(robot(), reference_gait());
  const double period = reference_gait()->gait.step_period;
  const double push_at = (2.0 + (phase_index + 0.5) / kPhases) * period;
  const Frame* f = &director.tick();
  while (f->time < push_at - 0.5 / director.rates().display) f = &director.tick();
  Command push;
  push.kind = Command::push;
  push.force = {0.0, direction * kDefaultPush, 0.0};
  push.duration = kPushDuration;
  director.post(push);
  while (f->step < 7 && !f->tipping) f = &director.tick();
  ASSERT_FALSE(f->tipping) << director.status().tipping_reason;
  EXPECT_EQ(f->walk, WalkState::walking);
}

}  // namespace
