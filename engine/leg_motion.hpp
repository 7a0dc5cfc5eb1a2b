#pragma once
// Prescribed leg kinematics q0 (physics.md, "Prescribed leg kinematics"): the six leg joint angles of one
// step and their exact first and second time derivatives, derived from measured human gait
// (models/human_gait/) and scaled to a step length L and a step period T.
//
// One step: phase s = t / T in [0, 1], single support throughout (the paper's instantaneous weight
// transfer at s = 0 and 1). Support-foot frame: origin at the centre of the support sole, x forward, z up.
// The support foot is flat and still; the swing sole centre leaves the ground at x = -L (s = 0) and lands
// flat at x = +L (s = 1), at rest at both ends; the pelvis stays level (pitch 0). The legs only pitch, so
// the lateral geometry is rigid: the feet stay under the hips at y = -/+ hip_width / 2.
//
// Angle conventions (URDF, every leg joint turns about +y). R_y(a) = [[cos a, 0, sin a], [0, 1, 0],
// [-sin a, 0, cos a]] takes +z to (sin a, 0, cos a): a positive pitch turns +z towards +x. A link's
// absolute pitch adds down the chain: thigh = pelvis + hip, shank = thigh + knee, foot = shank + ankle. A
// leg link hangs along -z at zero angle, so its far end sits at R_y(phi) (0, 0, -l) = -l (sin phi, 0,
// cos phi): knee = hip - l_thigh (sin phi_t, cos phi_t), ankle = knee - l_shank (sin phi_s, cos phi_s)
// in (x, z). Hence positive hip pitch swings the thigh back (extension), positive knee pitch is flexion,
// and positive ankle pitch takes the toes (+x of the foot, R_y(a) (1, 0, 0) = (cos a, 0, -sin a)) down
// (plantarflexion).
#include "errors.hpp"
#include "model.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace bopbop {

/// One measured gait cycle of one human leg: absolute sagittal pitch of the thigh and shank against the
/// phase of the cycle (0 = this leg's heel strike, 1 = its next one), in BopBop's convention (above).
/// The three vectors have one entry per sample, the same number.
struct HumanGait {
  std::string source;                  // the file it was read from
  std::vector<double> phase;           // strictly increasing, from 0 to 1
  std::vector<double> thigh_pitch;     // rad; = -(the file's thigh angle from vertical, + = distal end forward)
  std::vector<double> shank_pitch;     // rad; the same for the shank
  double contralateral_toe_off = 0.0;  // phase at which the other foot leaves the ground (single support starts)
  double ipsilateral_toe_off = 0.0;    // phase at which this foot leaves the ground (its swing starts)
};

/// Reads a derived 101-point cycle (models/human_gait/derived_*_leg_cycle_101pts.csv): '#' comment lines,
/// one of which states "ipsilateral toe-off at X %; contralateral toe-off at Y %", then a header row and
/// comma-separated rows; the columns used are pct_gait_cycle (%), thigh_angle_from_vertical_deg and
/// shank_angle_from_vertical_deg (degrees); the result is in phase (0 to 1) and rad.
/// @throws ModelError naming the file (and the line, where there is one) when it cannot be opened,
///   has no header row or a missing column, a row with the wrong field count or a field that is not
///   a number, phases not increasing from 0 to 100 %, no events line, or toe-offs out of order.
HumanGait load_human_gait(const std::string& csv_path);

/// Support ankle, support knee, support hip, swing hip, swing knee, swing ankle: URDF angles (rad), their
/// rates (rad/s) and accelerations (rad/s^2), and the angles' cosines and sines.
struct LegJoints {
  using Vector = Eigen::Matrix<double, 6, 1>;  // indexed by leg_joint
  Vector q, qd, qdd;                           // rad, rad/s, rad/s^2
  Vector cos_q, sin_q;                         // cos q and sin q, from the inverse kinematics without trigonometry
};
/// What LegMotion::at() writes: everything; everything but q itself (four atan2 fewer: the frames
/// of the links need only cos q and sin q); or cos q and sin q alone (the joint-limit check).
enum class LegOutput { all, without_angles, rotations };
/// Indices into LegJoints' vectors (TreeDof already owns the bare names).
namespace leg_joint {
enum : int { support_ankle, support_knee, support_hip, swing_hip, swing_knee, swing_ankle };
}

/// A point of a sagittal path in the support-foot frame: m, m/s, m/s^2.
struct PathPoint {
  double x = 0.0, z = 0.0, xd = 0.0, zd = 0.0, xdd = 0.0, zdd = 0.0;
};

/// A polynomial in the phase s, c[0] + c[1] s + ... + c[kDegree] s^kDegree (coefficients in the
/// unit of the value: m for LegMotion's paths).
struct PhasePolynomial {
  static constexpr int kDegree = 8;  // of every leg path
  std::array<double, kDegree + 1> c{};
};

/// The prescribed leg motion of one step for a given body, gait data, step length and period. Immutable;
/// evaluation allocates nothing. Construction fits the human-shaped paths and checks the joint limits.
class LegMotion {
 public:
  /// \param[in] step_length L (m); step_period T (s).
  /// @throws ModelError when `geometry` has a non-positive or non-finite thigh or shank, or
  ///   non-finite offsets, or `gait` is unusable (unequal or non-increasing samples, a phase not
  ///   from 0 to 1, toe-offs out of order, a hip and swing ankle that do not move forward or a hip
  ///   that does not rise and fall, or a swing sole path that touches the ground).
  /// @throws ParameterError naming "step_length" outside [min_step_length, max_step_length] (m),
  ///   or one the legs cannot reach or that takes a joint past its limit, and "step_period"
  ///   outside [kMinPeriod, kMaxPeriod] (s).
  LegMotion(const LegGeometry& geometry, const HumanGait& gait, double step_length, double step_period);

  /// The six joints at time t (s), 0 <= t <= T (outside, the polynomials extrapolate); what
  /// LegOutput leaves out is left as it was. Throws nothing.
  void at(double t, LegJoints& out, LegOutput what = LegOutput::all) const;
  /// The pelvis origin (the hip-line centre for BopBop) at t (s), sagittal, support-foot frame.
  PathPoint pelvis(double t) const;
  /// The swing sole centre at t (s), sagittal, support-foot frame.
  PathPoint swing_sole(double t) const;
  /// L (m).
  double step_length() const { return length_; }
  /// T (s).
  double step_period() const { return period_; }

  /// Supported ranges (m). Step lengths scale with the leg, l = thigh + shank: [0.04 l, 0.815 l], which is
  /// 0.0196 m to 0.400 m for the shipped 1 m body. At 0.815 l the flat-footed ankles reach -0.78 rad
  /// (support ankle late in the step, swing ankle at lift-off), 0.02 rad inside their limit; below 0.04 l
  /// the robot marks time (and energy per metre loses its meaning). Throw nothing.
  static double min_step_length(const LegGeometry& geometry);
  static double max_step_length(const LegGeometry& geometry);
  /// Step periods (s). The paths have the same shape for every T, only the rates scale (qd ~ 1/T,
  /// qdd ~ 1/T^2), so these bound the dynamics rather than the geometry: at 0.815 l and 0.3 s (1.33 m/s on
  /// the 1 m body) the pelvis falls at up to 0.97 g mid-step and is thrown up at 6 g at the transfer.
  static constexpr double kMinPeriod = 0.3, kMaxPeriod = 2.0;

  /// The joint limits the motion is checked against at construction (rad).
  static constexpr double kHipLimit = 1.2;                  // |hip| <= 1.2
  static constexpr double kKneeMin = 0.05, kKneeMax = 2.3;  // flexion, kept off the straight-leg singularity
  static constexpr double kAnkleLimit = 0.8;                // |ankle| <= 0.8

 private:
  PathPoint hip_path(double t) const;
  // One leg's joints hip, knee, ankle of out, for its hip at p from its ankle (m, m/s, m/s^2).
  void put_leg(const PathPoint& p, int hip, int knee, int ankle, LegOutput what, LegJoints& out) const;

  double length_, period_, rate_;  // rate_ = 1 / T = ds/dt
  double thigh_, shank_;
  double inv_thigh_, inv_shank_;                     // 1 / thigh_, 1 / shank_: the inverse kinematics multiplies
  double ankle_x_, ankle_z_;                         // LegGeometry::ankle_from_sole, sagittal
  double pelvis_to_hip_x_, pelvis_to_hip_z_;         // LegGeometry::hip_from_pelvis, sagittal (zero for BopBop)
  PhasePolynomial hip_x_, hip_z_, sole_x_, sole_z_;  // m, functions of s
};

}  // namespace bopbop
