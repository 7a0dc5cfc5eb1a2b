#pragma once
// The independent Newton-Euler pass on the online stage's current state: what the tests of the
// walk (its torques, its floor wrench) hold the Motion Coordinator against.
#include "engine/motion_coordinator.hpp"
#include "engine/newton_euler.hpp"

namespace bopbop::test_support {

/// Newton-Euler for `mc`'s state and accelerations on `body` (the support foot held at the
/// coordinator's floor angles, its pseudo-joints still): the tree's torques (tree order), `ne`
/// filled (its floor_wrench among the rest).
inline VecTree newton_euler_of_walk(const Model& body, const MotionCoordinator& mc, NewtonEulerData& ne) {
  const SupportTree& tree = body.support_tree(mc.support());
  VecTree q = VecTree::Zero(), qd = VecTree::Zero(), qdd = VecTree::Zero();
  q[floor_roll] = mc.floor_angles()[0];
  q[floor_pitch] = mc.floor_angles()[1];
  for (int j = 0; j < kActuated; ++j) {
    q[tree.dof_of[j]] = mc.q()[j];
    qd[tree.dof_of[j]] = mc.qd()[j];
    qdd[tree.dof_of[j]] = mc.qdd()[j];
  }
  return inverse_dynamics(tree, q, qd, qdd, ne);
}

}  // namespace bopbop::test_support
