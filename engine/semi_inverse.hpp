#pragma once
// Paper 2.2.1, the semi-inverse step: with the leg motion q0 prescribed and the two foot-floor
// pseudo-joints held still with zero torque (the ZMP condition), equation 10 gives the
// compensating (waist) accelerations; then equation 1 gives every torque.
#include "leg_motion.hpp"
#include "zmp.hpp"

#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace bopbop {

/// The tree bodies moved by the compensating joints and by nothing else downstream of them:
/// [waist pitch, swing hip) in the tree order (the swing leg hangs from the pelvis, not the trunk).
constexpr std::pair<int, int> kCompensatingBodies = {tree_waist_pitch, swing_hip};

/// A waist angle past this (rad) is a trunk lying on its side: the step has failed.
constexpr double kFallen = 1.5;

/// Tree dofs of the prescribed leg joints, in the order of LegJoints.
constexpr std::array<int, 6> kPrescribed = {support_ankle, support_knee, support_hip,
                                            swing_hip,     swing_knee,   swing_ankle};

/// The trunk's second-order system q̈x = f(t, qx, q̇x) over one step, for the integrator. The
/// ZMP follows the schedule, piecewise constant: the integrator is handed breakpoints() and never
/// evaluates a piece across its ends. Holds its own workspace: evaluating it allocates nothing.
/// qx = (waist pitch, waist roll) in rad, q̇x in rad/s, q̈x in rad/s^2, t in s.
class TrunkSystem {
 public:
  /// `tree` and `legs` must outlive it; `schedule` must be validated (1 to kMaxSegments
  /// segments: it is not checked here). Throws nothing.
  TrunkSystem(const SupportTree& tree, const LegMotion& legs, const ZmpSchedule& schedule);

  /// Times (s) where the ZMP jumps, strictly inside (0, T): breakpoint_count() of them.
  const double* breakpoints() const { return breakpoint_.data(); }
  /// The schedule's segments less one.
  int breakpoint_count() const { return segments_ - 1; }
  /// The scheduled ZMP at t (s), in the support-foot frame (m); segment i holds for t < breakpoint i.
  const Vec3& zmp_at(double t) const;

  /// q̈x from equation 10. False, with failure() saying why and where, when a waist angle has
  /// reached kFallen (or is NaN) or Phi is singular; throws nothing of its own.
  bool operator()(double t, const Vec2& qx, const Vec2& qxd, Vec2& qxdd);

  /// The whole tree's q, q̇, q̈ at t (dim kDof, tree order; rad, rad/s, rad/s^2): prescribed legs,
  /// still pseudo-joints, and the trunk's. Throws nothing.
  void tree_state(double t, const Vec2& qx, const Vec2& qxd, const Vec2& qxdd, VecN& q, VecN& qd, VecN& qdd) const;

  /// Why the last failed evaluation failed.
  const std::string& failure() const { return failure_; }
  /// Calls so far: the cost of a solve.
  long evaluations() const { return evaluations_; }
  /// Calls at an instant whose legs' part was computed or remembered already (a sensitivity
  /// bundle's perturbed copies, and flows whose steps fall where an earlier flow's did).
  long legs_reused() const { return legs_reused_; }

  /// Instants whose legs' part is remembered: a flow clipped to the sample grid evaluates about
  /// 1,450 on the reference gait, and one started close to it lands on most of the same instants.
  static constexpr int kRememberedInstants = 2048;

 private:
  // What the trunk's bodies need of the rest of the tree at an instant: the frame and motion of
  // the body they hang from (the pelvis) and the other bodies' part of equation 9's moment.
  struct LegsAtInstant {
    Mat3 R;                                 // the pelvis' orientation
    Vec3 origin, omega, alpha, acc_origin;  // m, rad/s, rad/s^2, m/s^2
    Vec3 moment;                            // N m
  };

  // The legs at t: their joints in cos_q_, sin_q_, qd_, qdd_, the frames and accelerations of
  // every body but the trunk's in kin_, and those bodies' part of equation 9's moment.
  void prescribe_legs(double t);
  // The slot of remembered_ that instant t may occupy (direct-mapped by its bits).
  std::size_t slot(double t) const;
  // The legs' part at t from remembered_, when it is there.
  bool recall_legs(double t);

  const SupportTree& tree_;
  const LegMotion& legs_;
  int segments_ = 0;
  std::array<double, GaitParameters::kMaxSegments> breakpoint_{};
  std::array<Vec3, GaitParameters::kMaxSegments> zmp_;
  TreeKinematics kin_;
  VecN cos_q_ = VecN::Ones(), sin_q_ = VecN::Zero(), qd_ = VecN::Zero(), qdd_ = VecN::Zero();  // tree order
  Vec3 legs_moment_ = Vec3::Zero();  // N m: sum over the legs' bodies of p_i^ZMP x F^L_i + M^L_i
  double kin_time_ = std::numeric_limits<double>::quiet_NaN();  // the time of the legs' part of all these
  int pelvis_;                                                  // the tree body the trunk's bodies hang from
  // kRememberedInstants each, allocated once: the instant each slot holds (s, NaN for none), and
  // what it holds (left uninitialised until used: only the slots a solve visits are touched).
  std::vector<double> remembered_t_;
  std::unique_ptr<LegsAtInstant[]> remembered_;
  std::string failure_;
  long evaluations_ = 0, legs_reused_ = 0;
};

}  // namespace bopbop
