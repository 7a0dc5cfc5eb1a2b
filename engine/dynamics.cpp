#include "dynamics.hpp"

namespace bopbop {

namespace {
const Vec3 kG(0.0, 0.0, -kGravity);
}

void inertial_coefficients(const SupportTree& tree, const TreeKinematics& kin, InertialCoefficients& c) {
  const auto carried_by = ancestor_masks(tree);
  for (int j = 0; j < kDof; ++j) {
    const LinkState& s = kin.link[j];
    const double m = tree.body[j].inertia.mass;
    c.a[j].setZero();
    c.b[j].setZero();
    for (int k = 0; k < kDof; ++k) {
      if (!(carried_by[j] & (1u << k))) continue;
      const Vec3& e_k = kin.link[k].axis;
      c.a[j].col(k) = -m * e_k.cross(s.com - kin.link[k].origin);
      c.b[j].col(k) = -s.inertia * e_k;
    }
    c.a0[j] = -m * s.acc_com;
    c.b0[j] = -(s.inertia * s.alpha + s.omega.cross(s.inertia * s.omega));
  }
}

void mass_matrix_and_bias(const SupportTree& tree, const TreeKinematics& kin, const InertialCoefficients& c, MatN& H,
                          VecN& h) {
  const auto carried_by = ancestor_masks(tree);
  for (int i = 0; i < kDof; ++i) {
    const Vec3& e_i = kin.link[i].axis;
    const Vec3& Z_i = kin.link[i].origin;
    Eigen::Matrix<double, 3, kDof> row_sum = Eigen::Matrix<double, 3, kDof>::Zero();
    Vec3 bias_sum = Vec3::Zero();
    for (int j = 0; j < kDof; ++j) {
      if (!(carried_by[j] & (1u << i))) continue;  // equation 5 sums over the bodies joint i carries
      const Vec3 p_ji = kin.link[j].com - Z_i;
      for (int k = 0; k < kDof; ++k) row_sum.col(k) += c.b[j].col(k) + p_ji.cross(c.a[j].col(k));
      bias_sum += c.b0[j] + p_ji.cross(c.a0[j] + tree.body[j].inertia.mass * kG);
    }
    H.row(i) = -e_i.transpose() * row_sum;
    h[i] = -e_i.dot(bias_sum);
  }
}

void paper_dynamics(const SupportTree& tree, const VecN& q, const VecN& qd, PaperDynamics& out) {
  link_frames(tree, q, out.kin);  // stages 1 and 2
  link_inertias(tree, out.kin);
  link_accelerations(tree, qd, VecN::Zero(), out.kin);                  // stage 3, velocity-product part
  inertial_coefficients(tree, out.kin, out.coefficients);               // stage 4: equation 3
  mass_matrix_and_bias(tree, out.kin, out.coefficients, out.H, out.h);  // equations 5 to 7
}

}  // namespace bopbop
