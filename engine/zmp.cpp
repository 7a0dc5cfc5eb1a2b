#include "zmp.hpp"

namespace bopbop {

namespace {

const Vec3 kG(0.0, 0.0, -kGravity);

bool massless(const Inertia& inertia) { return inertia.mass == 0.0 && inertia.rotational == Mat3::Zero(); }

// J_world v = R (J (R^T v)), J the body-frame rotational inertia (kg m^2).
Vec3 world_inertia_times(const LinkState& s, const Mat3& J, const Vec3& v) { return s.R * (J * (s.R.transpose() * v)); }

}  // namespace

Vec3 zmp_moment(const SupportTree& tree, const TreeKinematics& kin, const Vec3& p_zmp, int begin, int end) {
  Vec3 moment = Vec3::Zero();  // sum_i p_i^ZMP x F^L_i + M^L_i at q̈x = 0
  for (int i = begin; i < end; ++i) {
    const Inertia& inertia = tree.body[i].inertia;
    if (massless(inertia)) continue;  // floor-roll and waist links: no force
    const LinkState& s = kin.link[i];
    const Mat3& J = inertia.rotational;
    const Vec3 F = -inertia.mass * s.acc_com + inertia.mass * kG;  // equations 2 to 4
    // M^L = -(J alpha + omega x J omega), in the body frame (J's) and turned back: R^T (a x b) = R^T a x R^T b.
    const Vec3 w = s.R.transpose() * s.omega, alpha = s.R.transpose() * s.alpha;
    const Vec3 M = -(s.R * (J * alpha + w.cross(J * w)));
    moment += (s.com - p_zmp).cross(F) + M;
  }
  return moment;
}

Mat2 zmp_matrix(const SupportTree& tree, const TreeKinematics& kin, const Vec3& p_zmp, int begin, int end) {
  const auto carried_by = ancestor_masks(tree);
  Eigen::Matrix<double, 3, 2> columns = Eigen::Matrix<double, 3, 2>::Zero();
  for (int i = begin; i < end; ++i) {
    const Inertia& inertia = tree.body[i].inertia;
    if (massless(inertia)) continue;
    const LinkState& s = kin.link[i];
    for (int j = 0; j < 2; ++j) {
      const int x = kCompensating[j];
      if (!(carried_by[i] & (1u << x))) continue;
      const Vec3& e = kin.link[x].axis;
      const Vec3 a = -inertia.mass * e.cross(s.com - kin.link[x].origin);  // a_{i x_j}
      const Vec3 b = -world_inertia_times(s, inertia.rotational, e);       // b_{i x_j}
      columns.col(j) += (s.com - p_zmp).cross(a) + b;
    }
  }
  return columns.topRows<2>();  // u_x, u_y
}

void zmp_equations(const SupportTree& tree, const TreeKinematics& kin, const Vec3& p_zmp, ZmpEquations& eq) {
  eq.Phi = zmp_matrix(tree, kin, p_zmp);
  eq.phi = zmp_moment(tree, kin, p_zmp).head<2>();
}

Vec2 zmp_from_floor_wrench(const Vec6& wrench) {
  const Vec3 n = wrench.head<3>(), f = wrench.tail<3>();
  return Vec2(-n.y() / f.z(), n.x() / f.z());
}

Vec3 zmp_point(const ZmpSegment& segment, Side support) {
  return Vec3(segment.x, lateral_sign(support) * segment.y, 0.0);
}

}  // namespace bopbop
