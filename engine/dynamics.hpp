#pragma once
// Paper section 2.1, stage 4: the link forces and torques in terms of q̈ (the a and b vectors of
// equation 3), summed from the tips (equation 5) into P = H q̈ + h (equations 6 and 7).
// This is the paper's construction, kept for fidelity and as the reference the faster passes
// are tested against; newton_euler.hpp is the independent formulation.
#include "kinematics.hpp"

namespace bopbop {

/// Equation 3 for every body j: F^I_j = sum_k a_jk q̈_k + a0_j,  M^I_j = sum_k b_jk q̈_k + b0_j.
/// Indexed by tree body j (dim kDof); every vector in the support-foot frame.
struct InertialCoefficients {
  std::array<Eigen::Matrix<double, 3, kDof>, kDof> a, b;  // column k: a_jk (kg m = N per rad/s^2),
                                                          //   b_jk (kg m^2); zero unless k moves j
  std::array<Vec3, kDof> a0, b0;                          // N, N m: the q̈-free parts
};

/// Equation 3 from the stage-3 kinematics (link_frames, link_inertias, then link_accelerations
/// with q̈ = 0):
///   a_jk = -m_j e_k x (C_j - Z_k),  b_jk = -J_j e_k            for every joint k that moves body j
///   a0_j = -m_j a_Cj(q̈=0),         b0_j = -(J_j alpha_j(q̈=0) + w_j x J_j w_j)
/// Throws nothing.
void inertial_coefficients(const SupportTree& tree, const TreeKinematics& kin, InertialCoefficients& c);

/// Equation 7 (with equations 2, 4, 5 and 6), complex chain summed over the bodies each joint carries:
///   H_ik = -e_i . sum_{j carried by i and k} (b_jk + p_ji x a_jk)
///   h_i  = -e_i . sum_{j carried by i} (b0_j + p_ji x (a0_j + m_j g)),   p_ji = C_j - Z_i
/// \param[out] H The mass matrix (kDof x kDof, kg m^2 = N m per rad/s^2), tree order.
/// \param[out] h The bias torques, gravity and velocity products (dim kDof, N m), tree order.
/// Throws nothing.
void mass_matrix_and_bias(const SupportTree& tree, const TreeKinematics& kin, const InertialCoefficients& c, MatN& H,
                          VecN& h);

/// Everything paper_dynamics() computes: the kinematics, equation 3's coefficients, H and h.
struct PaperDynamics {
  TreeKinematics kin;
  InertialCoefficients coefficients;
  MatN H;  // kg m^2 (N m per rad/s^2)
  VecN h;  // N m
};
/// The whole paper pipeline at (q, q̇): stages 1 to 4, so that P = H q̈ + h (equation 7).
/// \param[in] q The tree's joint angles (dim kDof, rad), tree order.
/// \param[in] qd Their rates (dim kDof, rad/s). Throws nothing.
void paper_dynamics(const SupportTree& tree, const VecN& q, const VecN& qd, PaperDynamics& out);

}  // namespace bopbop
