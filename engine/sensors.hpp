#pragma once
// What a controller on a real BopBop would read (the paper's future controller "will integrate
// information from feet sole pressure sensors and joint positions"), made from the online stage's
// state with seeded noise, so that a run repeats exactly (docs/online.md, "Sensors"):
//   - joint encoders: angle and rate of the eight joints, with noise and quantisation;
//   - the support sole's pressure: its centre of pressure (the ZMP of the floor's wrench, support-foot
//     frame) and the normal force, with noise;
//   - an IMU on the trunk: its orientation in the world and its angular rate in the trunk's frame,
//     with noise and a constant bias on the rate.
// Noise is Gaussian, drawn from one generator seeded by SensorNoise::seed, in a fixed order per reading.
#include "motion_coordinator.hpp"

#include <cstdint>
#include <random>

namespace bopbop {

/// Standard deviations of the sensors' noise (0: none), the encoders' resolution and the IMU's
/// rate bias, and the seed. Each value has its accepted range, checked by validate().
struct SensorNoise {
  double encoder_angle = 0.0;         // rad, sd
  double encoder_rate = 0.0;          // rad/s, sd
  double encoder_resolution = 0.0;    // rad, the step the angle is quantised to (0: none)
  double cop = 0.0;                   // m, sd, on each axis of the centre of pressure
  double normal_force = 0.0;          // N, sd
  double imu_angle = 0.0;             // rad, sd, of a small rotation about each trunk axis
  double imu_rate = 0.0;              // rad/s, sd, on each axis
  Vec3 imu_rate_bias = Vec3::Zero();  // rad/s, added to the rate, trunk frame
  std::uint64_t seed = 1;

  static constexpr Range kAngle{0.0, 0.1}, kRate{0.0, 10.0}, kResolution{0.0, 0.1};    // rad, rad/s, rad
  static constexpr Range kCop{0.0, 0.05}, kNormalForce{0.0, 200.0}, kBias{-1.0, 1.0};  // m, N, rad/s
};

/// @throws ParameterError naming the field ("noise.encoder_angle", ...) and its range.
void validate(const SensorNoise& noise);

/// One reading of every sensor, at one instant of the walk.
struct SensorReadings {
  double time = 0.0;  // s, simulated
  long step = 0;
  Side support = Side::right;
  VecA q = VecA::Zero(), qd = VecA::Zero();  // rad, rad/s: encoders, actuated order
  Vec2 cop = Vec2::Zero();                   // m, support-foot frame (x forward from the sole centre, y left)
  double normal_force = 0.0;                 // N, the floor's push on the support sole
  Eigen::Quaterniond trunk_orientation = Eigen::Quaterniond::Identity();  // trunk frame in the world
  Vec3 trunk_rate = Vec3::Zero();                                         // rad/s, trunk frame
  // Not measured but known: the solved gait's reference now (what the built-in feedback tracks)
  // and its torques, to which a controller's are added (rad, rad/s, N m; actuated order).
  VecA reference_q = VecA::Zero(), reference_qd = VecA::Zero(), feed_forward = VecA::Zero();
};

/// The sensors of one run: read() gives the readings of the walk's current state.
class Sensors {
 public:
  /// @throws ParameterError as validate() does.
  explicit Sensors(const SensorNoise& noise = {});
  /// Readings of `motion`'s last sample with the noise; each call draws the next numbers.
  SensorReadings read(const MotionCoordinator& motion);
  /// What the encoders and the sole's pressure read wrong of `motion`'s last sample (the readings
  /// less the truth), for the built-in feedback, which reads no other sensor: the same numbers as
  /// read()'s first ones, without the IMU's kinematics.
  SensorError feedback_error(const MotionCoordinator& motion);
  /// The generator back to the seed: the same walk then reads the same numbers again.
  void restart() { generator_.seed(noise_.seed); }
  const SensorNoise& noise() const { return noise_; }

 private:
  double gauss(double sd) { return sd > 0.0 ? sd * normal_(generator_) : 0.0; }
  void read_encoders(const MotionCoordinator& motion, VecA& q, VecA& qd);  // the first draws of a reading
  Vec2 read_cop(const MotionCoordinator& motion);                          // the next two

  SensorNoise noise_;
  std::mt19937_64 generator_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace bopbop
