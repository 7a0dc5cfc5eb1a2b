#pragma once
// The Zero Moment Point: the ZMP equations that give the compensating accelerations (paper
// equations 9 and 10), and the ZMP recomputed from the motion, independently, for checks.
#include "gait.hpp"
#include "kinematics.hpp"
#include "newton_euler.hpp"

namespace bopbop {

/// The compensating joints q_x (the waist), as tree dofs, in the order of every 2-vector.
constexpr std::array<int, 2> kCompensating = {tree_waist_pitch, tree_waist_roll};

/// Equation 10: Phi q̈x + phi = 0, the x and y components of equation 9
///   u_k . sum_i (p_i^ZMP x F^L_i + M^L_i) = 0,   p_i^ZMP = C_i - p^ZMP,
/// i.e. the foot-floor pseudo-joint torques about axes through the ZMP vanish.
struct ZmpEquations {
  Mat2 Phi;  // kg m^2 (N m per rad/s^2); row k: moment about u_k, column j: q̈ of x_j
  Vec2 phi;  // N m, the moments at q̈x = 0 (support-foot frame x and y)
};

/// kin must hold link_frames and link_accelerations for the prescribed q̈0 with q̈x = 0, so that
/// F^L = -m a_C + m g there is the q̈x-free part of equation 9 (phi), and Phi collects
/// the a and b vectors of the compensating joints:
///   Phi_kj = u_k . sum_{i carried by x_j} (p_i^ZMP x a_{i x_j} + b_{i x_j}).
/// p_zmp: the ZMP in the support-foot frame (m). Throws nothing.
void zmp_equations(const SupportTree& tree, const TreeKinematics& kin, const Vec3& p_zmp, ZmpEquations& eq);

/// The point on the floor (z = 0) where the floor's wrench has no horizontal moment:
/// x = -n_y / f_z, y = n_x / f_z (m), from the wrench [n (N m) about the origin; f (N)] on the
/// robot, support-foot frame. Not finite when f_z = 0; throws nothing.
Vec2 zmp_from_floor_wrench(const Vec6& wrench);

/// The schedule's ZMP for the step whose support foot is `support`, in the support-foot frame
/// (m, z = 0; y mirrored for the left foot: the schedule's +y points inwards).
Vec3 zmp_point(const ZmpSegment& segment, Side support);

}  // namespace bopbop
