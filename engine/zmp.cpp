#include "zmp.hpp"

namespace bopbop {

namespace {
const Vec3 kG(0.0, 0.0, -kGravity);
}

void zmp_equations(const SupportTree& tree, const TreeKinematics& kin, const Vec3& p_zmp, ZmpEquations& eq) {
  const auto carried_by = ancestor_masks(tree);
  Vec3 moment = Vec3::Zero();  // sum_i p_i^ZMP x F^L_i + M^L_i at q̈x = 0
  Eigen::Matrix<double, 3, 2> columns = Eigen::Matrix<double, 3, 2>::Zero();
  for (int i = 0; i < kDof; ++i) {
    const LinkState& s = kin.link[i];
    const double m = tree.body[i].inertia.mass;
    const Mat3& J = tree.body[i].inertia.rotational;  // body frame: J_world v = R (J (R^T v))
    if (m == 0.0 && J == Mat3::Zero()) continue;      // massless (floor-roll and waist links): no force
    const auto J_world = [&](const Vec3& v) { return Vec3(s.R * (J * (s.R.transpose() * v))); };
    const Vec3 p = s.com - p_zmp;
    const Vec3 F = -m * s.acc_com + m * kG;  // equations 2 to 4
    const Vec3 M = -(J_world(s.alpha) + s.omega.cross(J_world(s.omega)));
    moment += p.cross(F) + M;
    for (int j = 0; j < 2; ++j) {
      const int x = kCompensating[j];
      if (!(carried_by[i] & (1u << x))) continue;
      const Vec3& e = kin.link[x].axis;
      const Vec3 a = -m * e.cross(s.com - kin.link[x].origin);  // a_{i x_j}
      const Vec3 b = -J_world(e);                               // b_{i x_j}
      columns.col(j) += p.cross(a) + b;
    }
  }
  eq.Phi = columns.topRows<2>();  // u_x, u_y
  eq.phi = moment.head<2>();
}

Vec2 zmp_from_floor_wrench(const Vec6& wrench) {
  const Vec3 n = wrench.head<3>(), f = wrench.tail<3>();
  return Vec2(-n.y() / f.z(), n.x() / f.z());
}

Vec3 zmp_point(const ZmpSegment& segment, Side support) {
  return Vec3(segment.x, lateral_sign(support) * segment.y, 0.0);
}

}  // namespace bopbop
