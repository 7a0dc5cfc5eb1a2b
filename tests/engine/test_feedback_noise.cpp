// The built-in feedback reading noisy sensors (Command::set_noise, docs/online.md "Sensor noise on
// the built-in feedback"): no noise walks bit for bit as no sensors at all; the noise reaches the
// torques, the same seed walks the same again, a reset repeats it, another seed walks otherwise;
// a little noise is walked through, enough of it tips the robot.
#include "engine/director.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace bopbop;

namespace {

using test_support::robot;

std::shared_ptr<const Solution> reference_gait() {
  static const auto gait = std::make_shared<const Solution>(solve_gait(robot().model, robot().human, GaitParameters{}));
  return gait;
}

SensorNoise noise(double encoder_angle, std::uint64_t seed) {
  SensorNoise n;
  n.encoder_angle = encoder_angle;        // rad
  n.encoder_rate = 10.0 * encoder_angle;  // rad/s
  n.cop = 0.002;                          // m
  n.seed = seed;
  return n;
}

// The torques of every frame of `seconds` walked, with `noise` set first (none: never set).
std::vector<JointValues> torques_walked(const SensorNoise* noise, double seconds, bool reset_midway = false,
                                        bool* tipped = nullptr) {
  Director director(robot(), reference_gait());
  if (noise) director.post(set_noise_command(noise));
  std::vector<JointValues> out;
  const int ticks = static_cast<int>(seconds * DirectorRates{}.display);
  for (int k = 0; k < ticks; ++k) {
    if (reset_midway && k == ticks / 2) {
      Command reset;
      reset.kind = Command::reset;
      director.post(reset);
    }
    out.push_back(director.tick().torque);
  }
  if (tipped) *tipped = director.status().tipping;
  return out;
}

TEST(FeedbackNoise, NoneWalksBitForBitAsTheTrueState) {
  const SensorNoise zero;  // every deviation 0
  EXPECT_EQ(torques_walked(&zero, 2.0), torques_walked(nullptr, 2.0));
}

TEST(FeedbackNoise, ReachesTheTorquesAndTheSameSeedWalksTheSameAgain) {
  const SensorNoise a = noise(5e-4, 7), b = noise(5e-4, 8);
  const auto truth = torques_walked(nullptr, 2.0), first = torques_walked(&a, 2.0);
  EXPECT_NE(first, truth);
  EXPECT_EQ(torques_walked(&a, 2.0), first);
  EXPECT_NE(torques_walked(&b, 2.0), first);
  // A reset restarts the generator: the second half of the ticks repeats the first.
  const auto reset = torques_walked(&a, 2.0, true);
  const std::size_t half = reset.size() / 2;
  for (std::size_t k = 1; k < half; ++k) EXPECT_EQ(reset[half + k], reset[k]) << "tick " << k << " after the reset";
}

TEST(FeedbackNoise, ALittleIsWalkedThroughAndEnoughTipsTheRobot) {
  bool tipped = true;
  const SensorNoise little = noise(5e-4, 3), much = noise(1e-2, 3);
  torques_walked(&little, 6.0, false, &tipped);
  EXPECT_FALSE(tipped) << "0.5 mrad of encoder noise";
  torques_walked(&much, 6.0, false, &tipped);
  EXPECT_TRUE(tipped) << "10 mrad of encoder noise";
}

TEST(FeedbackNoise, OutOfRangeIsRefusedByName) {
  SensorNoise bad;
  bad.cop = 1.0;
  try {
    set_noise_command(&bad);
    FAIL() << "accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "noise.cop");
  }
}

}  // namespace
