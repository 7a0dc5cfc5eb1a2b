#include "sensors.hpp"

#include <cmath>

namespace bopbop {

void validate(const SensorNoise& n) {
  check_range("noise.encoder_angle", n.encoder_angle, SensorNoise::kAngle, "rad");
  check_range("noise.encoder_rate", n.encoder_rate, SensorNoise::kRate, "rad/s");
  check_range("noise.encoder_resolution", n.encoder_resolution, SensorNoise::kResolution, "rad");
  check_range("noise.cop", n.cop, SensorNoise::kCop, "m");
  check_range("noise.normal_force", n.normal_force, SensorNoise::kNormalForce, "N");
  check_range("noise.imu_angle", n.imu_angle, SensorNoise::kAngle, "rad");
  check_range("noise.imu_rate", n.imu_rate, SensorNoise::kRate, "rad/s");
  for (int k = 0; k < 3; ++k)
    check_range("noise.imu_rate_bias[" + std::to_string(k) + "]", n.imu_rate_bias[k], SensorNoise::kBias, "rad/s");
}

Sensors::Sensors(const SensorNoise& noise) : noise_(noise), generator_(noise.seed) { validate(noise); }

void Sensors::read_encoders(const MotionCoordinator& motion, VecA& q, VecA& qd) {
  const double step = noise_.encoder_resolution;
  for (int j = 0; j < kActuated; ++j) {
    const double angle = motion.q()[j] + gauss(noise_.encoder_angle);
    q[j] = step > 0.0 ? step * std::round(angle / step) : angle;  // an encoder counts whole steps
    qd[j] = motion.qd()[j] + gauss(noise_.encoder_rate);
  }
}

Vec2 Sensors::read_cop(const MotionCoordinator& motion) {
  Vec2 cop = motion.zmp();  // the centre of pressure is the ZMP of the floor's wrench (paper 2.2.1)
  cop.x() += gauss(noise_.cop);
  cop.y() += gauss(noise_.cop);
  return cop;
}

SensorError Sensors::feedback_error(const MotionCoordinator& motion) {
  SensorError e;
  read_encoders(motion, e.q, e.qd);
  e.q -= motion.q();
  e.qd -= motion.qd();
  e.zmp = read_cop(motion) - motion.zmp();
  return e;
}

SensorReadings Sensors::read(const MotionCoordinator& motion) {
  SensorReadings r;
  r.time = motion.time();
  r.step = motion.step();
  r.support = motion.support();
  read_encoders(motion, r.q, r.qd);
  r.cop = read_cop(motion);
  r.normal_force = motion.floor_wrench()[5] + gauss(noise_.normal_force);
  const Mat3 R = motion.trunk_pose().linear();
  // The IMU's attitude error: a small rotation about the trunk's axes, exp([e]x) with e ~ N(0, sd^2).
  const Vec3 e(gauss(noise_.imu_angle), gauss(noise_.imu_angle), gauss(noise_.imu_angle));
  const Mat3 error = e.norm() > 0.0 ? Eigen::AngleAxisd(e.norm(), e.normalized()).toRotationMatrix() : Mat3::Identity();
  r.trunk_orientation = Eigen::Quaterniond(R * error).normalized();
  const Vec3 rate_noise(gauss(noise_.imu_rate), gauss(noise_.imu_rate), gauss(noise_.imu_rate));
  r.trunk_rate = R.transpose() * motion.trunk_angular_velocity() + noise_.imu_rate_bias + rate_noise;
  const NominalPoint reference = motion.reference();
  r.reference_q = reference.q;
  r.reference_qd = reference.qd;
  r.feed_forward = reference.torque;
  return r;
}

}  // namespace bopbop
