// The sensors (engine/sensors.hpp): without noise they read the walk's state, checked against
// independent formulations (the centre of pressure and the normal force from the Newton-Euler
// pass's floor wrench, the IMU's rate from the trunk's orientation one motion cycle later); with
// noise, the spread, bias and quantisation stated, and the same numbers again for the same seed.
#include "engine/sensors.hpp"
#include "newton_euler_of_walk.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace bopbop;

namespace {

using test_support::model;

// The floor's wrench the Newton-Euler pass finds for the coordinator's state and accelerations.
Vec6 newton_euler_floor_wrench(const MotionCoordinator& mc) {
  NewtonEulerData ne;
  test_support::newton_euler_of_walk(model(), mc, ne);
  return ne.floor_wrench;
}

// Mean and standard deviation of a sample.
struct Spread {
  double mean = 0.0, sd = 0.0;
};
Spread spread(const std::vector<double>& x) {
  Spread s;
  for (double v : x) s.mean += v / static_cast<double>(x.size());
  for (double v : x) s.sd += (v - s.mean) * (v - s.mean) / static_cast<double>(x.size() - 1);
  s.sd = std::sqrt(s.sd);
  return s;
}

std::string refused_field(const SensorNoise& noise) {
  try {
    validate(noise);
  } catch (const ParameterError& e) {
    return e.field();
  }
  return "";
}

TEST(Sensors, WithoutNoiseTheyReadTheStateAndThePressureIsTheNewtonEulerFloorWrench) {
  const FlatGround ground;
  MotionCoordinator mc(model(), ground, test_support::reference_gait());
  Sensors sensors;
  int checked = 0;
  for (int cycle = 1; cycle <= 2000 && !mc.fallen(); ++cycle) {  // past the first step boundary (0.75 s)
    mc.cycle();
    if (cycle % 20) continue;
    const SensorReadings r = sensors.read(mc);
    EXPECT_EQ(r.q, mc.q());
    EXPECT_EQ(r.qd, mc.qd());
    EXPECT_EQ(r.support, mc.support());
    const Vec6 w = newton_euler_floor_wrench(mc);
    // The centre of pressure: where the floor's moment about the horizontal axes vanishes.
    const Vec2 cop(-w[1] / w[5], w[0] / w[5]);
    EXPECT_LT((r.cop - cop).norm(), 1e-9) << "cycle " << cycle;
    EXPECT_NEAR(r.normal_force, w[5], 1e-9 * w[5]) << "cycle " << cycle;
    EXPECT_TRUE(model().sole.contains(r.cop.x(), r.cop.y()));
    ++checked;
  }
  EXPECT_FALSE(mc.fallen()) << mc.reason();
  EXPECT_EQ(checked, 100);
}

TEST(Sensors, TheImuRateIsTheRateOfChangeOfTheTrunksOrientation) {
  const FlatGround ground;
  MotionCoordinator mc(model(), ground, test_support::reference_gait());
  Sensors sensors;
  const double dt = 1.0 / mc.settings().rate;
  double largest = 0.0;
  for (int cycle = 1; cycle <= 1500; ++cycle) {
    const SensorReadings before = sensors.read(mc);
    mc.cycle();
    if (mc.step() != before.step) continue;  // the rates jump at a boundary (the feet change)
    const SensorReadings after = sensors.read(mc);
    // Central difference: R0^T R1 = exp([w dt]x) with w the trunk-frame rate at mid-interval.
    const Eigen::AngleAxisd turn(before.trunk_orientation.conjugate() * after.trunk_orientation);
    const Vec3 rate = turn.angle() * turn.axis() / dt;
    const Vec3 mid = 0.5 * (before.trunk_rate + after.trunk_rate);
    EXPECT_LT((rate - mid).norm(), 2e-3 + 1e-3 * mid.norm()) << "cycle " << cycle;
    largest = std::max(largest, mid.norm());
  }
  EXPECT_GT(largest, 0.1);  // rad/s: the trunk does turn, so the comparison means something
}

TEST(Sensors, NoiseHasTheStatedSpreadAndTheBiasItsMean) {
  const FlatGround ground;
  MotionCoordinator mc(model(), ground, test_support::reference_gait());
  for (int cycle = 0; cycle < 300; ++cycle) mc.cycle();
  SensorNoise noise;
  noise.encoder_angle = 0.002;
  noise.encoder_rate = 0.05;
  noise.cop = 0.003;
  noise.normal_force = 4.0;
  noise.imu_rate = 0.02;
  noise.imu_angle = 0.01;
  noise.imu_rate_bias = Vec3(0.01, -0.02, 0.005);
  Sensors truth, sensors(noise);
  const SensorReadings exact = truth.read(mc);
  constexpr int kReadings = 20000;
  std::vector<double> angle, rate, cop, force, imu_rate_x, imu_rate_y, attitude_sq;
  for (int k = 0; k < kReadings; ++k) {
    const SensorReadings r = sensors.read(mc);
    angle.push_back(r.q[right_knee_pitch] - exact.q[right_knee_pitch]);
    rate.push_back(r.qd[waist_roll] - exact.qd[waist_roll]);
    cop.push_back(r.cop.y() - exact.cop.y());
    force.push_back(r.normal_force - exact.normal_force);
    imu_rate_x.push_back(r.trunk_rate.x() - exact.trunk_rate.x());
    imu_rate_y.push_back(r.trunk_rate.y() - exact.trunk_rate.y());
    const double a = Eigen::AngleAxisd(exact.trunk_orientation.conjugate() * r.trunk_orientation).angle();
    attitude_sq.push_back(a * a);
  }
  // A sample sd of n = 20000 normal draws is within 2 % of sigma with probability far above
  // 1 - 1e-6 (its relative sd is 1 / sqrt(2 n) = 0.5 %); a mean within 5 sigma / sqrt(n).
  const auto expect_spread = [&](const std::vector<double>& x, double mean, double sd, const char* what) {
    const Spread s = spread(x);
    EXPECT_NEAR(s.sd, sd, 0.02 * sd) << what;
    EXPECT_NEAR(s.mean, mean, 5.0 * sd / std::sqrt(kReadings)) << what;
  };
  expect_spread(angle, 0.0, noise.encoder_angle, "encoder angle");
  expect_spread(rate, 0.0, noise.encoder_rate, "encoder rate");
  expect_spread(cop, 0.0, noise.cop, "centre of pressure");
  expect_spread(force, 0.0, noise.normal_force, "normal force");
  expect_spread(imu_rate_x, noise.imu_rate_bias.x(), noise.imu_rate, "IMU rate x");
  expect_spread(imu_rate_y, noise.imu_rate_bias.y(), noise.imu_rate, "IMU rate y");
  // The attitude error's angle squared is a sum of three squared normal draws: mean 3 sd^2.
  EXPECT_NEAR(spread(attitude_sq).mean, 3.0 * noise.imu_angle * noise.imu_angle,
              0.05 * 3.0 * noise.imu_angle * noise.imu_angle);
}

TEST(Sensors, EncodersCountWholeStepsOfTheirResolution) {
  const FlatGround ground;
  MotionCoordinator mc(model(), ground, test_support::reference_gait());
  SensorNoise noise;
  noise.encoder_resolution = 2.0 * M_PI / 4096.0;  // a 12-bit encoder
  Sensors sensors(noise);
  for (int cycle = 0; cycle < 500; ++cycle) {
    mc.cycle();
    const SensorReadings r = sensors.read(mc);
    for (int j = 0; j < kActuated; ++j) {
      const double steps = r.q[j] / noise.encoder_resolution;
      EXPECT_NEAR(steps, std::round(steps), 1e-6);
      EXPECT_LE(std::abs(r.q[j] - mc.q()[j]), 0.5 * noise.encoder_resolution + 1e-15);
    }
  }
}

TEST(Sensors, TheSameSeedReadsTheSameNumbersAndRestartRepeatsThem) {
  const FlatGround ground;
  MotionCoordinator mc(model(), ground, test_support::reference_gait());
  SensorNoise noise;
  noise.encoder_angle = 0.01;
  noise.cop = 0.002;
  noise.imu_rate = 0.1;
  Sensors a(noise), b(noise);
  noise.seed = 2;
  Sensors c(noise);
  const SensorReadings first = a.read(mc);
  const SensorReadings same = b.read(mc), other = c.read(mc);
  EXPECT_EQ(first.q, same.q);
  EXPECT_EQ(first.cop, same.cop);
  EXPECT_EQ(first.trunk_rate, same.trunk_rate);
  EXPECT_NE(first.q, other.q);
  EXPECT_NE(a.read(mc).q, first.q);  // each reading draws new numbers
  a.restart();
  EXPECT_EQ(a.read(mc).q, first.q);
}

TEST(Sensors, RefusesNoiseOutOfRangeNamingTheField) {
  const auto with = [](auto set) {
    SensorNoise n;
    set(n);
    return refused_field(n);
  };
  EXPECT_EQ(with([](SensorNoise&) {}), "");
  EXPECT_EQ(with([](SensorNoise& n) { n.encoder_angle = -0.001; }), "noise.encoder_angle");
  EXPECT_EQ(with([](SensorNoise& n) { n.encoder_rate = NAN; }), "noise.encoder_rate");
  EXPECT_EQ(with([](SensorNoise& n) { n.encoder_resolution = 0.2; }), "noise.encoder_resolution");
  EXPECT_EQ(with([](SensorNoise& n) { n.cop = 0.1; }), "noise.cop");
  EXPECT_EQ(with([](SensorNoise& n) { n.normal_force = 1e3; }), "noise.normal_force");
  EXPECT_EQ(with([](SensorNoise& n) { n.imu_angle = 1.0; }), "noise.imu_angle");
  EXPECT_EQ(with([](SensorNoise& n) { n.imu_rate = 11.0; }), "noise.imu_rate");
  EXPECT_EQ(with([](SensorNoise& n) { n.imu_rate_bias[2] = 2.0; }), "noise.imu_rate_bias[2]");
  EXPECT_THROW(Sensors(SensorNoise{-1.0}), ParameterError);
}

}  // namespace
