#pragma once
// The independent formulation the paper's H and h are held against: Featherstone's recursive
// Newton-Euler algorithm with 6-D spatial vectors in each body's own frame (Featherstone 2008,
// Rigid Body Dynamics Algorithms, table 5.1). It shares nothing with dynamics.cpp but the Model.
#include "model.hpp"

namespace bopbop {

/// A spatial vector [angular; linear]: a motion [rad/s; m/s] or a wrench [N m; N].
using Vec6 = Eigen::Matrix<double, 6, 1>;
/// A spatial transform or inertia, acting on Vec6.
using Mat6 = Eigen::Matrix<double, 6, 6>;
/// One value per tree dof, tree order (dim kDof; the same type as kinematics.hpp's VecN).
using VecTree = Eigen::Matrix<double, kDof, 1>;

/// What inverse_dynamics() writes: per tree body, in the body's own frame.
struct NewtonEulerData {
  std::array<Mat6, kDof> X;        // parent-to-body motion transform ^iX_lambda(i)
  std::array<Vec6, kDof> v, a, f;  // velocity, acceleration (gravity as an upward floor acceleration), wrench
  Vec6 floor_wrench;               // [moment about the support-frame origin; force] the floor exerts on the robot
};

/// tau = RNEA(q, q̇, q̈) with gravity (0, 0, -g) when `gravity` is true. Also fills floor_wrench.
/// \param[in] q, qd, qdd The tree's angles, rates and accelerations (dim kDof; rad, rad/s, rad/s^2).
/// Returns the torques of all kDof joints (N m, tree order; the pseudo-joints' too). Throws nothing.
VecTree inverse_dynamics(const SupportTree& tree, const VecTree& q, const VecTree& qd, const VecTree& qdd,
                         NewtonEulerData& d, bool gravity = true);

/// Spatial inertia of a body about its frame origin (Featherstone eq. 2.63), 6 x 6 on
/// [angular; linear]: blocks in kg m^2, kg m and kg. Throws nothing.
Mat6 spatial_inertia(const Inertia& inertia);

}  // namespace bopbop
