#pragma once
// The independent formulation the paper's H and h are held against: Featherstone's recursive
// Newton-Euler algorithm with 6-D spatial vectors in each body's own frame (Featherstone 2008,
// Rigid Body Dynamics Algorithms, table 5.1). It shares nothing with dynamics.cpp but the Model.
#include "model.hpp"

namespace bopbop {

using Vec6 = Eigen::Matrix<double, 6, 1>;  // spatial vector [angular; linear]
using Mat6 = Eigen::Matrix<double, 6, 6>;
using VecTree = Eigen::Matrix<double, kDof, 1>;

struct NewtonEulerData {
  std::array<Mat6, kDof> X;   // parent-to-body motion transform ^iX_lambda(i)
  std::array<Vec6, kDof> v, a, f;
  Vec6 floor_wrench;          // [moment about the support-frame origin; force] the floor exerts on the robot
};

// tau = RNEA(q, q̇, q̈) with gravity (0, 0, -g) when `gravity` is true. Also fills floor_wrench.
VecTree inverse_dynamics(const SupportTree& tree, const VecTree& q, const VecTree& qd, const VecTree& qdd,
                         NewtonEulerData& d, bool gravity = true);

// Spatial inertia of a body about its frame origin (Featherstone eq. 2.63).
Mat6 spatial_inertia(const Inertia& inertia);

}  // namespace bopbop
