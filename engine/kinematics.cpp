#include "kinematics.hpp"

#include <cmath>

namespace bopbop {

// R * Rot(axis, q). BopBop's joints turn about a frame axis, where this touches two columns
// (12 flops) instead of a full product; q = 0 (the still pseudo-joints) costs nothing.
Mat3 rotate(const Mat3& R, const Vec3& axis, double q) {
  if (q == 0.0) return R;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if (axis[j] != 0.0 || axis[k] != 0.0) continue;
    // Rot(e_i, a) takes e_j to c e_j + s e_k and e_k to -s e_j + c e_k.
    const double a = axis[i] * q, c = std::cos(a), sn = std::sin(a);
    Mat3 out;
    out.col(i) = R.col(i);
    out.col(j) = c * R.col(j) + sn * R.col(k);
    out.col(k) = c * R.col(k) - sn * R.col(j);
    return out;
  }
  return R * Eigen::AngleAxisd(q, axis).toRotationMatrix();
}

void link_frames(const SupportTree& tree, const VecN& q, TreeKinematics& kin, int begin, int end) {
  for (int j = begin; j < end; ++j) {
    const TreeBody& b = tree.body[j];
    LinkState& s = kin.link[j];
    Mat3 R_parent = Mat3::Identity();
    Vec3 p_parent = Vec3::Zero();
    if (b.parent >= 0) {
      R_parent = kin.link[b.parent].R;
      p_parent = kin.link[b.parent].origin;
    }
    // joint frame at q_j = 0 (placements are rarely rotated: skip the product then)
    const Mat3 R_joint = b.placement.linear() == Mat3::Identity() ? R_parent : Mat3(R_parent * b.placement.linear());
    s.origin = p_parent + R_parent * b.placement.translation();
    s.axis = R_joint * b.axis;
    s.R = rotate(R_joint, b.axis, q[j]);
    s.com = s.origin + s.R * b.inertia.com;
  }
}

void link_accelerations(const SupportTree& tree, const VecN& qd, const VecN& qdd, TreeKinematics& kin, int begin,
                        int end) {
  for (int j = begin; j < end; ++j) {
    const TreeBody& b = tree.body[j];
    LinkState& s = kin.link[j];
    Vec3 w_p = Vec3::Zero(), alpha_p = Vec3::Zero(), a_p = Vec3::Zero(), Z_p = s.origin;
    if (b.parent >= 0) {
      const LinkState& p = kin.link[b.parent];
      w_p = p.omega;
      alpha_p = p.alpha;
      Z_p = p.origin;
      a_p = p.acc_origin;
    }
    const Vec3 r = s.origin - Z_p;  // joint centre, fixed on the parent body
    s.acc_origin = a_p + alpha_p.cross(r) + w_p.cross(w_p.cross(r));
    s.omega = w_p + s.axis * qd[j];
    s.alpha = alpha_p + s.axis * qdd[j] + w_p.cross(s.axis * qd[j]);
    const Vec3 c = s.com - s.origin;
    s.acc_com = s.acc_origin + s.alpha.cross(c) + s.omega.cross(s.omega.cross(c));
  }
}

void link_inertias(const SupportTree& tree, TreeKinematics& kin) {
  for (int j = 0; j < kDof; ++j) {
    LinkState& s = kin.link[j];
    s.inertia = s.R * tree.body[j].inertia.rotational * s.R.transpose();
  }
}

std::array<unsigned, kDof> ancestor_masks(const SupportTree& tree) {
  std::array<unsigned, kDof> mask{};
  for (int j = 0; j < kDof; ++j) {
    const int p = tree.body[j].parent;
    mask[j] = (1u << j) | (p >= 0 ? mask[p] : 0u);
  }
  return mask;
}

Pose link_pose(const SupportTree& tree, const TreeKinematics& kin, int body) {
  Pose body_pose = Pose::Identity();
  body_pose.linear() = kin.link[body].R;
  body_pose.translation() = kin.link[body].origin;
  return body_pose * tree.body[body].link_in_body;
}

}  // namespace bopbop
