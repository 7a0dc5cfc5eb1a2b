#pragma once
// A solved gait read as functions of time, for the online stage (docs/online.md, "Feed-forward"):
// the nominal angles, rates and torques of a step at any instant, mirrored for a left-support step.
#include "forward_dynamics.hpp"
#include "solution.hpp"
#include "zmp.hpp"

#include <array>
#include <memory>

namespace bopbop {

/// The mirror image of an actuated vector (left and right legs swapped, waist roll negated).
VecA mirrored(const VecA& v);
/// The same 8 values (actuated order) as an Eigen vector.
VecA to_vec(const JointValues& v);

/// The nominal motion of a solved step at any time t in [0, T]: angles, rates, accelerations and
/// torques, and the ZMP the schedule puts on the support sole then.
struct NominalPoint {
  VecA q, qd, qdd, torque;  // rad, rad/s, rad/s^2, N m; actuated order
  Vec2 zmp = Vec2::Zero();  // m, support-foot frame (the schedule's y mirrored for the left foot)
};

/// A solved gait read as functions of time. The samples are smooth between ZMP breakpoints and the
/// torques (and q̈) jump at them, so each schedule segment is interpolated on its own samples only:
/// cubic Lagrange through the four nearest samples of the segment (fewer if it has fewer),
/// extrapolated up to the segment's ends. The error is O(dt^4) in the sample interval dt: solve
/// at a rate of at least the motion rate for a faithful open loop (docs/online.md).
class Nominal {
 public:
  /// @throws ParameterError naming "gait" for a solution that cannot be walked: none, no samples
  ///   (fewer than 2, or missing q, q̇ or torque), not the right foot's step, samples not spanning
  ///   [0, T] (to 1e-9 T), a schedule of 0 or more than kMaxSegments segments, or a segment
  ///   without a sample.
  explicit Nominal(std::shared_ptr<const Solution> solution);

  /// The solved gait read.
  const std::shared_ptr<const Solution>& solution() const { return solution_; }
  /// T (s).
  double period() const { return period_; }
  /// L (m).
  double length() const { return solution_->gait.step_length; }
  /// Segments of the ZMP schedule.
  int segments() const { return segments_; }
  /// End of segment i (s): the schedule's breakpoints, then T for the last segment.
  double segment_end(int i) const { return end_[i]; }

  /// At t (s) of a step with support foot `support`, evaluated on segment `segment` (which must
  /// contain t, or have t at one of its ends: that end's one-sided value). Throws nothing.
  void at(double t, int segment, Side support, NominalPoint& out) const;

 private:
  std::shared_ptr<const Solution> solution_;
  double period_ = 0.0;
  int segments_ = 0;
  std::array<double, GaitParameters::kMaxSegments> end_{};
  std::array<int, GaitParameters::kMaxSegments> first_{}, last_{};  // sample index range per segment
};

}  // namespace bopbop
