// Model uncertainty (engine/model_mismatch.hpp): the online stage integrates the simulated robot's
// dynamics, not those of the model the gait was solved on and the feedback computes with. Checked
// with the independent Newton-Euler pass: the walked motion's torques are what the simulated
// robot needs for its accelerations, and not what the model would.
#include "engine/director.hpp"
#include "engine/dynamics.hpp"
#include "engine/model_mismatch.hpp"
#include "engine/motion_coordinator.hpp"
#include "engine/solution_io.hpp"
#include "newton_euler_of_walk.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>

using namespace bopbop;

namespace {

using test_support::model;

// A trunk 15 % heavier, its mass centre 2 cm further forward: a prototype's battery, say.
const ModelMismatch kHeavyTrunk = {{"trunk", 1.15, 1.15, Vec3(0.02, 0.0, 0.0)}};

std::string refused_field(const ModelMismatch& mismatch) {
  try {
    mismatched(model(), mismatch);
  } catch (const ParameterError& e) {
    return e.field();
  }
  return "";
}

// The actuated torques the Newton-Euler pass finds for the coordinator's current state on `body`.
VecA torques_on(const Model& body, const MotionCoordinator& mc) {
  NewtonEulerData ne;
  return actuated(body.support_tree(mc.support()), test_support::newton_euler_of_walk(body, mc, ne));
}

TEST(ModelMismatch, ChangesTheNamedLinksMassPropertiesAndTheTotal) {
  const Model simulated = mismatched(model(), kHeavyTrunk);
  const auto trunk = static_cast<std::size_t>(model().trunk);
  const Inertia& was = model().links[trunk].inertia;
  const Inertia& now = simulated.links[trunk].inertia;
  EXPECT_DOUBLE_EQ(now.mass, 1.15 * was.mass);
  EXPECT_LT((now.rotational - 1.15 * was.rotational).norm(), 1e-12);
  EXPECT_LT((now.com - was.com - Vec3(0.02, 0.0, 0.0)).norm(), 1e-12);
  EXPECT_NEAR(simulated.mass, model().mass + 0.15 * was.mass, 1e-12);
  // The trees carry the change: the trunk body's inertia is no longer the model's.
  const SupportTree& t0 = model().support_tree(Side::right);
  const SupportTree& t1 = simulated.support_tree(Side::right);
  const int body = t0.dof_of[waist_roll];
  EXPECT_NEAR(t1.body[body].inertia.mass, 1.15 * t0.body[body].inertia.mass, 1e-12);
}

TEST(ModelMismatch, TheWalkedMotionObeysTheSimulatedRobotsDynamicsNotTheModels) {
  const Model simulated = mismatched(model(), kHeavyTrunk);
  const FlatGround ground;
  MotionCoordinator mc(model(), ground, test_support::reference_gait(), {}, &simulated);
  double largest_gap = 0.0;
  for (int cycle = 1; cycle <= 3000 && !mc.fallen(); ++cycle) {
    mc.cycle();
    if (cycle % 50) continue;
    const double scale = mc.torque().cwiseAbs().maxCoeff();
    EXPECT_LT((torques_on(simulated, mc) - mc.torque()).cwiseAbs().maxCoeff(), 1e-9 * scale) << "cycle " << cycle;
    largest_gap = std::max(largest_gap, (torques_on(model(), mc) - mc.torque()).cwiseAbs().maxCoeff());
  }
  EXPECT_FALSE(mc.fallen()) << mc.reason();
  // The model would have needed other torques for the same motion: 15 % of a 16 kg trunk and
  // 2 cm of lever are several N m at the waist and the support leg (7.2 N m measured).
  EXPECT_GT(largest_gap, 2.0);
}

TEST(ModelMismatch, TheBalanceControllerWalksTenStepsOnTheMismatchedRobot) {
  const Model simulated = mismatched(model(), kHeavyTrunk);
  const FlatGround ground;
  MotionCoordinator mc(model(), ground, test_support::reference_gait(), {}, &simulated);
  while (mc.step() < 10 && !mc.fallen()) mc.cycle();
  EXPECT_FALSE(mc.fallen()) << mc.reason();
}

TEST(ModelMismatch, NoMismatchWalksExactlyAsTheModel) {
  const Model same = mismatched(model(), {});
  const FlatGround ground;
  MotionCoordinator a(model(), ground, test_support::reference_gait());
  MotionCoordinator b(model(), ground, test_support::reference_gait(), {}, &same);
  for (int cycle = 0; cycle < 1500; ++cycle) {
    a.cycle();
    b.cycle();
  }
  EXPECT_EQ(a.q(), b.q());
  EXPECT_EQ(a.torque(), b.torque());
}

// The Director's walk as its loop has it now (a snapshot, taken at the next tick).
Snapshot snapshot_of(Director& director) {
  Command c;
  c.kind = Command::snapshot;
  c.snapshot_of = std::make_shared<std::promise<Snapshot>>();
  auto future = c.snapshot_of->get_future();
  director.post(c);
  director.tick();
  return future.get();
}

Command set_mismatch(const ModelMismatch& mismatch) { return set_mismatch_command(model(), mismatch); }

TEST(ModelMismatch, SetOnTheLiveWalkTheNextCyclesObeyTheNewRobotsDynamicsAndNoneGoesBack) {
  Director director(test_support::robot(), test_support::reference_gait());
  for (int tick = 0; tick < 30; ++tick) director.tick();
  director.post(set_mismatch(kHeavyTrunk));
  director.tick();
  const Model heavy = mismatched(model(), kHeavyTrunk);  // the same numbers as the Director's copy
  const Snapshot now = snapshot_of(director);
  const MotionCoordinator& mc = now.modules.motion();
  const double scale = mc.torque().cwiseAbs().maxCoeff();
  EXPECT_LT((torques_on(heavy, mc) - mc.torque()).cwiseAbs().maxCoeff(), 1e-9 * scale);
  EXPECT_GT((torques_on(model(), mc) - mc.torque()).cwiseAbs().maxCoeff(), 0.5);
  ASSERT_TRUE(director.status().mismatch);
  EXPECT_EQ(director.status().mismatch->at(0).link, "trunk");
  ASSERT_EQ(now.robots.size(), 2u);
  EXPECT_TRUE(now.robots[0]);  // the snapshot keeps the robot it simulates alive

  director.post(set_mismatch({}));
  director.tick();
  const Snapshot later = snapshot_of(director);
  const MotionCoordinator& back = later.modules.motion();
  EXPECT_LT((torques_on(model(), back) - back.torque()).cwiseAbs().maxCoeff(), 1e-9 * scale);
  EXPECT_FALSE(director.status().mismatch);
}

TEST(ModelMismatch, TheLiveWalkGoesOnOnTheMismatchedRobotAndAChangeWhileFallingIsSafe) {
  Director director(test_support::robot(), test_support::reference_gait());
  director.post(set_mismatch(kHeavyTrunk));
  Frame f = director.tick();
  while (f.step < 6 && !f.tipping) f = director.tick();
  EXPECT_FALSE(f.tipping) << director.status().tipping_reason;
  ASSERT_TRUE(f.mismatch);
  Command push;
  push.kind = Command::push;
  push.force = {0.0, 300.0, 0.0};
  push.duration = 0.3;
  director.post(push);
  while (!f.tipping) f = director.tick();
  director.post(set_mismatch({{"trunk", 0.8, 0.8, Vec3::Zero()}}));  // the fall goes on as the robot it fell as
  director.post(set_mismatch({}));
  for (int tick = 0; tick < 240 && f.walk != WalkState::fallen; ++tick) f = director.tick();
  EXPECT_EQ(f.walk, WalkState::fallen);
  EXPECT_FALSE(f.mismatch);
}

TEST(ModelMismatch, BadMismatchesAreRefusedByField) {
  EXPECT_EQ(refused_field({{"tail", 1.1, 1.1, Vec3::Zero()}}), "mismatch[0].link");
  EXPECT_EQ(refused_field({{"pen", 1.1, 1.1, Vec3::Zero()}}), "mismatch[0].link");  // massless
  EXPECT_EQ(refused_field({{"trunk", 1.1, 1.1, Vec3::Zero()}, {"trunk", 1.0, 1.0, Vec3::Zero()}}), "mismatch[1].link");
  EXPECT_EQ(refused_field({{"trunk", 3.0, 1.0, Vec3::Zero()}}), "mismatch[0].mass_scale");
  EXPECT_EQ(refused_field({{"trunk", 1.0, 0.1, Vec3::Zero()}}), "mismatch[0].inertia_scale");
  EXPECT_EQ(refused_field({{"trunk", 1.0, 1.0, Vec3(0.0, 0.0, 0.5)}}), "mismatch[0].com_shift[2]");
  EXPECT_EQ(refused_field({{"trunk", NAN, 1.0, Vec3::Zero()}}), "mismatch[0].mass_scale");
}

TEST(ModelMismatch, JsonGivesTheInertiaTheMassScaleUnlessSetAndNamesBadFields) {
  const ModelMismatch m = mismatch_from_json(nlohmann::json::parse(R"([{"link": "trunk", "mass_scale": 1.2}])"));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].inertia_scale, 1.2);
  EXPECT_EQ(m[0].com_shift, Vec3::Zero());
  const auto field = [](const char* text) {
    try {
      mismatch_from_json(nlohmann::json::parse(text));
    } catch (const ParameterError& e) {
      return e.field();
    }
    return std::string();
  };
  EXPECT_EQ(field(R"({"link": "trunk"})"), "mismatch");
  EXPECT_EQ(field(R"([{"mass_scale": 1.2}])"), "mismatch[0].link");
  EXPECT_EQ(field(R"([{"link": "trunk", "com_shift": [1, 2]}])"), "mismatch[0].com_shift");
  EXPECT_EQ(field(R"([{"link": "trunk", "colour": 1}])"), "mismatch[0].colour");
}

}  // namespace
