#include "kinematics.hpp"

#include <cmath>

namespace bopbop {

namespace {

// out = R Rot(axis, q) from c = cos q, s = sin q (out not R). BopBop's joints turn about a frame
// axis, where this touches two columns (12 flops) instead of a full product.
void rotate_into(const Mat3& R, const Vec3& axis, double c, double s, Mat3& out) {
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if (axis[j] != 0.0 || axis[k] != 0.0) continue;
    // Rot(e_i, a) takes e_j to c e_j + s e_k and e_k to -s e_j + c e_k; a = axis_i q, axis_i = +-1.
    const double sn = axis[i] * s;
    out.col(i) = R.col(i);
    out.col(j) = c * R.col(j) + sn * R.col(k);
    out.col(k) = c * R.col(k) - sn * R.col(j);
    return;
  }
  out = R * Eigen::AngleAxisd(std::atan2(s, c), axis).toRotationMatrix();  // any other axis
}

const LinkState kFloor{};  // the support-foot frame, the parent of the tree's root

}  // namespace

Mat3 rotate(const Mat3& R, const Vec3& axis, double c, double s) {
  Mat3 out;
  rotate_into(R, axis, c, s, out);
  return out;
}

Mat3 rotate(const Mat3& R, const Vec3& axis, double q) {
  return q == 0.0 ? R : rotate(R, axis, std::cos(q), std::sin(q));  // q = 0: the still pseudo-joints
}

void link_frames(const SupportTree& tree, const VecN& q, TreeKinematics& kin, int begin, int end) {
  VecN c = VecN::Ones(), s = VecN::Zero();
  for (int j = begin; j < end; ++j) {
    c[j] = std::cos(q[j]);
    s[j] = std::sin(q[j]);
  }
  link_frames(tree, c, s, kin, begin, end);
}

void link_frames(const SupportTree& tree, const VecN& cos_q, const VecN& sin_q, TreeKinematics& kin, int begin,
                 int end) {
  for (int j = begin; j < end; ++j) {
    const TreeBody& b = tree.body[j];
    LinkState& s = kin.link[j];
    const LinkState& p = b.parent >= 0 ? kin.link[b.parent] : kFloor;
    s.origin = p.origin + p.R * b.placement.translation();
    if (b.placement.linear() == Mat3::Identity()) {  // placements are rarely rotated: skip the product then
      s.axis = p.R * b.axis;
      rotate_into(p.R, b.axis, cos_q[j], sin_q[j], s.R);
    } else {
      const Mat3 R_joint = p.R * b.placement.linear();  // joint frame at q_j = 0
      s.axis = R_joint * b.axis;
      rotate_into(R_joint, b.axis, cos_q[j], sin_q[j], s.R);
    }
    s.com = s.origin + s.R * b.inertia.com;
  }
}

void link_accelerations(const SupportTree& tree, const VecN& qd, const VecN& qdd, TreeKinematics& kin, int begin,
                        int end) {
  for (int j = begin; j < end; ++j) {
    const TreeBody& b = tree.body[j];
    LinkState& s = kin.link[j];
    const LinkState& p = b.parent >= 0 ? kin.link[b.parent] : kFloor;
    const Vec3 r = s.origin - p.origin;  // joint centre, fixed on the parent body
    s.acc_origin = p.acc_origin + p.alpha.cross(r) + p.omega.cross(p.omega.cross(r));
    s.omega = p.omega + s.axis * qd[j];
    s.alpha = p.alpha + s.axis * qdd[j] + p.omega.cross(s.axis * qd[j]);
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
