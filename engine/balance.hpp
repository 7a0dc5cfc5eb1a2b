#pragma once
// The online stage's balance controller (docs/online.md, "Balance"): the paper's semi-inverse step
// run in closed loop, as its future controller intends ("information from feet sole pressure
// sensors and joint positions to compute the dynamic compensation of the trunk"). The six leg
// joints track their reference (computed torque with a PD on the error); the two waist joints get
// the accelerations for which the floor's ZMP is where the controller wants it (equation 9 with
// the robot's actual state), that is
//   - the schedule's point of the gait being walked,
//   - moved to bring the trunk back to its reference (a PD on the waist's error, turned into the
//     ZMP offset that produces it),
//   - corrected by the difference between the ZMP it commanded and the ZMP it sensed at the last
//     sample (a disturbance it does not know, such as a push, shows up only there),
//   - and kept a margin inside the sole: when the trunk's return would need the ZMP past it, the
//     ZMP stays at the margin and the trunk returns more slowly.
// The torques are then P = H_aa q̈ + h_a (equation 1) on the controller's model, which knows no
// push. On the solved step, with no error and no disturbance, P is exactly the solved torque.
#include "forward_dynamics.hpp"
#include "nominal.hpp"

namespace bopbop {

/// The balance controller's gains.
struct BalanceGains {
  double leg_frequency = 10.0;   // Hz: the legs' error closes as ë + 2 zeta w ė + w^2 e = 0, w = 2 pi f
  double leg_damping = 1.0;      // zeta
  double trunk_frequency = 2.0;  // Hz: the waist's error, likewise, while the ZMP is inside its margin
  double trunk_damping = 1.0;    // zeta
  double sole_margin = 0.004;    // m: the commanded ZMP stays this far inside the sole's edges
};

/// What the controller senses besides the joints' angles and rates: the ZMP it expects minus the
/// one the sole's pressure showed at the last sample (m, support-foot frame).
struct BalanceSensing {
  Vec2 zmp_offset = Vec2::Zero();
};

/// One evaluation of the controller.
struct BalanceCommand {
  VecA qdd = VecA::Zero();     // rad/s^2, the accelerations it asks for (actuated order)
  VecA torque = VecA::Zero();  // N m, P = H_aa q̈ + h_a on its model
  Vec2 zmp = Vec2::Zero();     // m, support-foot frame: where it means the sensed ZMP to be
  bool saturated = false;      // the trunk's return was limited by the sole's margin
};

/// The controller's torques at the state the dynamics `d` were computed at (held_foot_dynamics
/// with no external force: the controller's model), for the reference `ref` (its q, q̇, q̈ and ZMP)
/// and the state q (rad), q̇ (rad/s), actuated order. False when the ZMP equations are singular
/// or the floor would have to pull (f_z <= 0 for every waist acceleration): the robot is falling.
bool balance_command(const SupportTree& tree, const ForwardDynamicsData& d, const Sole& sole, const NominalPoint& ref,
                     const VecA& q, const VecA& qd, const BalanceSensing& sensing, const BalanceGains& gains,
                     BalanceCommand& out);

}  // namespace bopbop
