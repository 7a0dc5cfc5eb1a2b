#include "newton_euler.hpp"

namespace bopbop {

namespace {

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Motion transform from frame A to frame B, B at position r in A with orientation E (A to B).
Mat6 motion_transform(const Mat3& E, const Vec3& r) {
  Mat6 X = Mat6::Zero();
  X.topLeftCorner<3, 3>() = E;
  X.bottomRightCorner<3, 3>() = E;
  X.bottomLeftCorner<3, 3>() = -E * skew(r);
  return X;
}

// v x m (motion cross product) and v x* f (force cross product), Featherstone eq. 2.31-2.32.
Vec6 cross_motion(const Vec6& v, const Vec6& m) {
  Vec6 out;
  out << v.head<3>().cross(m.head<3>()), v.head<3>().cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return out;
}
Vec6 cross_force(const Vec6& v, const Vec6& f) {
  Vec6 out;
  out << v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>()), v.head<3>().cross(f.tail<3>());
  return out;
}

}  // namespace

Mat6 spatial_inertia(const Inertia& in) {
  const Mat3 C = skew(in.com);
  Mat6 I;
  I.topLeftCorner<3, 3>() = in.rotational + in.mass * C * C.transpose();
  I.topRightCorner<3, 3>() = in.mass * C;
  I.bottomLeftCorner<3, 3>() = in.mass * C.transpose();
  I.bottomRightCorner<3, 3>() = in.mass * Mat3::Identity();
  return I;
}

VecTree inverse_dynamics(const SupportTree& tree, const VecTree& q, const VecTree& qd, const VecTree& qdd,
                         NewtonEulerData& d, bool gravity) {
  // Forward pass: velocities and accelerations; gravity enters as an upward floor acceleration.
  Vec6 a_floor = Vec6::Zero();
  if (gravity) a_floor[5] = kGravity;
  for (int i = 0; i < kDof; ++i) {
    const TreeBody& b = tree.body[i];
    const Mat3 R = b.placement.linear() * Eigen::AngleAxisd(q[i], b.axis).toRotationMatrix();
    d.X[i] = motion_transform(R.transpose(), b.placement.translation());
    Vec6 S;
    S << b.axis, Vec3::Zero();
    const Vec6 v_parent = b.parent >= 0 ? d.v[b.parent] : Vec6::Zero();
    const Vec6 a_parent = b.parent >= 0 ? d.a[b.parent] : a_floor;
    d.v[i] = d.X[i] * v_parent + S * qd[i];
    d.a[i] = d.X[i] * a_parent + S * qdd[i] + cross_motion(d.v[i], S * qd[i]);
    const Mat6 I = spatial_inertia(b.inertia);
    d.f[i] = I * d.a[i] + cross_force(d.v[i], I * d.v[i]);
  }
  // Backward pass: joint torques, and each body's force carried to its parent.
  VecTree tau;
  d.floor_wrench.setZero();
  for (int i = kDof - 1; i >= 0; --i) {
    const TreeBody& b = tree.body[i];
    tau[i] = b.axis.dot(d.f[i].head<3>());
    const Vec6 f_parent = d.X[i].transpose() * d.f[i];
    if (b.parent >= 0)
      d.f[b.parent] += f_parent;
    else
      d.floor_wrench += f_parent;
  }
  return tau;
}

}  // namespace bopbop
