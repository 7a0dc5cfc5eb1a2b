#pragma once
// Paper section 2.1, stages 1 to 3 on the support-rooted tree: the frames of the links as
// functions of q, then their velocities and the accelerations of their mass centres.
// Everything here is expressed in the support-foot frame (the paper's reference frame 0).
#include "model.hpp"

namespace bopbop {

/// One value per tree dof, in the tree order of TreeDof (dim kDof = 10).
using VecN = Eigen::Matrix<double, kDof, 1>;
/// kDof x kDof, rows and columns in the tree order.
using MatN = Eigen::Matrix<double, kDof, kDof>;

/// What the passes write for one body of the tree (support-foot frame).
struct LinkState {
  Mat3 R = Mat3::Identity();       // body frame orientation (body to support-foot frame)
  Vec3 origin = Vec3::Zero();      // m, joint centre Z (the body frame origin)
  Vec3 axis = Vec3::UnitY();       // joint axis e_i (unit)
  Vec3 com = Vec3::Zero();         // m, mass centre
  Mat3 inertia = Mat3::Zero();     // kg m^2, rotational inertia about the mass centre, R J R^T (link_inertias)
  Vec3 omega = Vec3::Zero();       // rad/s, angular velocity
  Vec3 alpha = Vec3::Zero();       // rad/s^2, angular acceleration
  Vec3 acc_origin = Vec3::Zero();  // m/s^2, linear acceleration of the joint centre
  Vec3 acc_com = Vec3::Zero();     // m/s^2, linear acceleration of the mass centre (gravity excluded)
};

/// The state of every body of the tree, indexed by tree body (dim kDof).
struct TreeKinematics {
  std::array<LinkState, kDof> link;
};

/// R * Rot(axis, q) from cos q and sin q: two columns touched for a frame axis (BopBop's).
/// `axis` unit. Throws nothing.
Mat3 rotate(const Mat3& R, const Vec3& axis, double cos_q, double sin_q);
/// The same from q (rad), free for q = 0. Throws nothing.
Mat3 rotate(const Mat3& R, const Vec3& axis, double q);

/// Stages 1 and 2: frames of every body for joint angles q (stage 1 is q = 0: the placements).
/// R_j = R_parent * R_placement * Rot(axis, q_j).
/// Bodies [begin, end) only: the others must already hold this q's frames (their parents' at least).
/// \param[in] q The tree's joint angles (dim kDof, rad). Writes R, origin, axis and com; throws nothing.
void link_frames(const SupportTree& tree, const VecN& q, TreeKinematics& kin, int begin = 0, int end = kDof);
/// The same from the angles' cosines and sines (dim kDof each), for callers that have them without
/// trigonometry (the prescribed legs: LegJoints::cos_q, sin_q).
void link_frames(const SupportTree& tree, const VecN& cos_q, const VecN& sin_q, TreeKinematics& kin, int begin = 0,
                 int end = kDof);

/// The rotational inertias in the support-foot frame, J_world = R J R^T (kg m^2), after
/// link_frames. Throws nothing.
void link_inertias(const SupportTree& tree, TreeKinematics& kin);

/// Stage 3: angular velocities, and the accelerations of joint centres and mass centres for
/// joint accelerations qdd (with qdd = 0 this gives the velocity-product terms alone).
///   w_j = w_p + e_j qd_j
///   alpha_j = alpha_p + e_j qdd_j + w_p x e_j qd_j
///   a_Zj = a_Zp + alpha_p x (Z_j - Z_p) + w_p x (w_p x (Z_j - Z_p))
///   a_Cj = a_Zj + alpha_j x (C_j - Z_j) + w_j x (w_j x (C_j - Z_j))
/// \param[in] qd, qdd The tree's joint rates and accelerations (dim kDof; rad/s, rad/s^2).
/// After link_frames for bodies [begin, end), whose parents must be done already; throws nothing.
void link_accelerations(const SupportTree& tree, const VecN& qd, const VecN& qdd, TreeKinematics& kin, int begin = 0,
                        int end = kDof);

/// Bit k of ancestor_masks(tree)[j] is set when joint k moves body j (k is j or one of its
/// ancestors). Dim kDof; throws nothing.
std::array<unsigned, kDof> ancestor_masks(const SupportTree& tree);

/// Pose of the URDF link carried by tree body `body`, in the support-foot frame (m), from the
/// frames of link_frames. Throws nothing.
Pose link_pose(const SupportTree& tree, const TreeKinematics& kin, int body);

}  // namespace bopbop
