// An external controller in charge (engine/controller_port.hpp): the Director's control instants,
// what an answer does to the torques, misses and release, and the same run again for the same seed.
// The ports here are functions: the WebSocket endpoint is tested over the network (tests/api).
#include "engine/director.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <functional>

using namespace bopbop;

namespace {

using test_support::robot;

std::shared_ptr<const Solution> gait_at_motion_rate() {
  SolveOptions options;
  options.rate = DirectorRates{}.motion;
  static const auto gait =
      std::make_shared<const Solution>(solve_gait(robot().model, robot().human, GaitParameters{}, options));
  return gait;
}

// A controller that is a function of the readings; it keeps what it was sent.
class FunctionPort : public ControllerPort {
 public:
  using Law = std::function<ControllerAnswer(const SensorReadings&)>;
  explicit FunctionPort(Law law) : law_(std::move(law)) {}
  ControllerAnswer exchange(const SensorReadings& readings, double budget) override {
    sent.push_back(readings);
    budgets.push_back(budget);
    return law_(readings);
  }
  void fell(const std::string& reason) override { falls.push_back(reason); }
  std::vector<SensorReadings> sent;
  std::vector<std::string> falls;
  std::vector<double> budgets;

 private:
  Law law_;
};

ControllerAnswer torques(const VecA& added, bool feedback = true) {
  ControllerAnswer a;
  a.kind = ControllerAnswer::torques;
  a.command = {added, feedback};
  return a;
}

// A controller of its own, the built-in feedback off: computed-torque tracking of the reference the
// readings carry, on the controller's own copy of the model (the held foot taken as level, which
// the readings do not say): P = P_ff + H_aa(q) (w^2 e + 2 w ė), e = q_ref - q, w = 2 pi 10 Hz.
ControllerAnswer pd_law(const SensorReadings& r) {
  const SupportTree& tree = robot().model.support_tree(r.support);
  VecN q = VecN::Zero(), qd = VecN::Zero();
  for (int j = 0; j < kActuated; ++j) {
    q[tree.dof_of[j]] = r.q[j];
    qd[tree.dof_of[j]] = r.qd[j];
  }
  ForwardDynamicsData d;
  if (!held_foot_dynamics(tree, q, qd, ExternalForce{}, d)) return ControllerAnswer{};
  const double w = 2.0 * M_PI * 10.0;
  return torques(d.H_aa * (w * w * (r.reference_q - r.q) + 2.0 * w * (r.reference_qd - r.qd)), false);
}

Command take_control(std::shared_ptr<ControllerPort> port, const ControllerSettings& settings) {
  Command c;
  c.kind = Command::take_control;
  c.controller = std::move(port);
  c.controller_settings = settings;
  return c;
}

std::string refused_field(Director& director, const ControllerSettings& settings) {
  try {
    director.post(take_control(std::make_shared<FunctionPort>(pd_law), settings));
  } catch (const ParameterError& e) {
    return e.field();
  }
  return "";
}

// Ticks until `seconds` of simulated time have passed or the walk stops; the last frame.
Frame walk_for(Director& director, double seconds) {
  Frame f = director.tick();
  while (f.time < seconds && !f.tipping) f = director.tick();
  return f;
}

TEST(ExternalControl, InstantsComeEveryControlPeriodWithTheBudgetOfOnePeriodOverTheSpeed) {
  Director director(robot(), gait_at_motion_rate());
  auto port = std::make_shared<FunctionPort>([](const SensorReadings&) { return torques(VecA::Zero()); });
  ControllerSettings settings;
  settings.rate = 250.0;
  settings.timing = ControllerTiming::real_time;
  director.post(take_control(port, settings));
  Command speed;
  speed.kind = Command::speed;
  speed.speed_factor = 0.5;
  director.post(speed);
  walk_for(director, 1.0);
  ASSERT_GT(port->sent.size(), 200u);
  for (std::size_t k = 1; k < port->sent.size(); ++k) {
    EXPECT_NEAR(port->sent[k].time - port->sent[k - 1].time, 1.0 / 250.0, 1e-12) << k;
  }
  EXPECT_DOUBLE_EQ(port->budgets.back(), 1.0 / 250.0 / 0.5);
  const SimStatus s = director.status();
  EXPECT_TRUE(s.controller.external);
  EXPECT_EQ(s.controller.answers, static_cast<long>(port->sent.size()));
}

TEST(ExternalControl, ZeroTorquesWithTheFeedbackOnWalkExactlyAsTheBuiltInControl) {
  Director alone(robot(), gait_at_motion_rate()), driven(robot(), gait_at_motion_rate());
  driven.post(take_control(std::make_shared<FunctionPort>([](const SensorReadings&) { return torques(VecA::Zero()); }),
                           ControllerSettings{}));
  for (int tick = 0; tick < 200; ++tick) {  // past two step boundaries
    const Frame a = alone.tick(), b = driven.tick();
    ASSERT_EQ(a.q, b.q) << "tick " << tick;
    ASSERT_EQ(a.torque, b.torque) << "tick " << tick;
    EXPECT_TRUE(b.controller);
  }
}

TEST(ExternalControl, AControllerWithTheFeedbackOffWalksWhereTheSolvedTorquesAloneFall) {
  for (double rate : {1000.0, 200.0}) {
    Director director(robot(), gait_at_motion_rate());
    ControllerSettings settings;
    settings.rate = rate;
    settings.feedback = false;
    director.post(take_control(std::make_shared<FunctionPort>(pd_law), settings));
    const Frame f = walk_for(director, 6.0);
    EXPECT_FALSE(f.tipping) << rate << " Hz: " << director.status().tipping_reason;
    EXPECT_GE(f.step, 7) << rate << " Hz";
  }
  Director open_loop(robot(), gait_at_motion_rate());
  ControllerSettings settings;
  settings.feedback = false;
  auto port = std::make_shared<FunctionPort>([](const SensorReadings&) { return torques(VecA::Zero(), false); });
  open_loop.post(take_control(port, settings));
  EXPECT_TRUE(walk_for(open_loop, 6.0).tipping);  // so the controller's torques are what keeps it up
  for (int tick = 0; tick < 30; ++tick) open_loop.tick();
  ASSERT_EQ(port->falls.size(), 1u);  // told once
  EXPECT_EQ(port->falls[0], open_loop.status().tipping_reason);
}

TEST(ExternalControl, AReleasedControllerGivesTheTorquesBackToTheBuiltInControl) {
  Director director(robot(), gait_at_motion_rate());
  int calls = 0;
  director.post(take_control(std::make_shared<FunctionPort>([&calls](const SensorReadings&) {
                               ControllerAnswer a = torques(VecA::Constant(0.2));
                               if (++calls > 50) a = ControllerAnswer{ControllerAnswer::released, {}, "it went away"};
                               return a;
                             }),
                             ControllerSettings{}));
  const Frame f = walk_for(director, 3.0);
  EXPECT_FALSE(f.tipping) << director.status().tipping_reason;
  EXPECT_FALSE(f.controller);
  const SimStatus s = director.status();
  EXPECT_FALSE(s.controller.external);
  EXPECT_EQ(s.controller.released, "it went away");
  EXPECT_EQ(s.controller.answers, 50);
  EXPECT_EQ(calls, 51);
}

TEST(ExternalControl, MissesAreCountedAndHoldTheLastAnswerOrHandBackAsAsked) {
  for (OnMiss on_miss : {OnMiss::hold, OnMiss::built_in}) {
    Director director(robot(), gait_at_motion_rate());
    int calls = 0;
    ControllerSettings settings;
    settings.timing = ControllerTiming::real_time;
    settings.on_miss = on_miss;
    settings.feedback = false;
    // Every other answer is missed: held, the PD's last torques stay; handed back, the built-in
    // control takes those instants.
    director.post(take_control(std::make_shared<FunctionPort>([&calls](const SensorReadings& r) {
                                 return ++calls % 2 ? pd_law(r) : ControllerAnswer{ControllerAnswer::missed, {}, ""};
                               }),
                               settings));
    const Frame f = walk_for(director, 2.0);
    EXPECT_FALSE(f.tipping) << director.status().tipping_reason;
    EXPECT_EQ(f.controller_misses, calls / 2);
    EXPECT_GT(f.controller_misses, 150);
  }
}

// A damping of the waist's measured rate errors, added to the built-in control: its torques follow
// the noise, so another draw would walk another run. (A computed-torque controller on noisy
// encoders is no test of repeatability: w^2 H e turns 0.5 mrad into tens of N m, and the walk's
// first instant at the heel then falls or not with the last bit of the compiler's arithmetic.)
ControllerAnswer damping_law(const SensorReadings& r) {
  VecA added = VecA::Zero();
  for (int j : {waist_pitch, waist_roll}) added[j] = 0.5 * (r.reference_qd[j] - r.qd[j]);  // N m s/rad
  return torques(added);
}

TEST(ExternalControl, TheSameSeedGivesTheSameRunAndAResetRepeatsIt) {
  ControllerSettings settings;
  settings.noise.encoder_angle = 0.0005;
  settings.noise.encoder_rate = 0.01;
  settings.noise.imu_rate = 0.01;
  settings.noise.seed = 7;
  const auto run = [&](Director& director, const std::shared_ptr<FunctionPort>& port) {
    director.post(take_control(port, settings));
    EXPECT_FALSE(walk_for(director, 1.5).tipping) << director.status().tipping_reason;
    return port->sent;
  };
  Director a(robot(), gait_at_motion_rate()), b(robot(), gait_at_motion_rate());
  const auto first = run(a, std::make_shared<FunctionPort>(damping_law));
  const auto second = run(b, std::make_shared<FunctionPort>(damping_law));
  ASSERT_GE(first.size(), 290u);  // 1.5 s at 200 Hz
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) ASSERT_EQ(first[k].q, second[k].q) << k;
  EXPECT_NE(first[10].q, first[10].reference_q);  // noise there is
  auto port = std::make_shared<FunctionPort>(damping_law);
  a.post(take_control(port, settings));
  Command reset;
  reset.kind = Command::reset;
  a.post(reset);
  walk_for(a, 1.5);
  ASSERT_GE(port->sent.size(), first.size());
  for (std::size_t k = 0; k < first.size(); ++k) ASSERT_EQ(port->sent[k].q, first[k].q) << k;
}

TEST(ExternalControl, RefusesRatesThatAreNotAWholeFractionOfTheMotionRateAndNoiseOutOfRange) {
  Director director(robot(), gait_at_motion_rate());
  const auto with = [&](auto set) {
    ControllerSettings s;
    set(s);
    return refused_field(director, s);
  };
  EXPECT_EQ(with([](ControllerSettings& s) { s.rate = 40.0; }), "rate");
  EXPECT_EQ(with([](ControllerSettings& s) { s.rate = 2000.0; }), "rate");
  EXPECT_EQ(with([](ControllerSettings& s) { s.rate = 300.0; }), "rate");
  EXPECT_EQ(with([](ControllerSettings& s) { s.noise.cop = -1.0; }), "noise.cop");
  EXPECT_FALSE(director.status().controller.external);  // nothing was posted
  EXPECT_EQ(with([](ControllerSettings& s) { s.rate = 125.0; }), "");
}

}  // namespace
