#include "balance.hpp"

#include <algorithm>
#include <cmath>

namespace bopbop {

namespace {

constexpr std::array<int, 6> kLegJoints = {right_ankle_pitch, right_knee_pitch, right_hip_pitch,
                                           left_ankle_pitch,  left_knee_pitch,  left_hip_pitch};
constexpr std::array<int, 2> kWaistJoints = {waist_pitch, waist_roll};

// The two rows of equation 9 at the point p as functionals of the floor's wrench w = [n_O; f]:
// the floor's moment about the horizontal axes through p vanishes,
//   n_x - p_y f_z = 0,   n_y + p_x f_z = 0.
struct ZmpRows {
  Eigen::Matrix<double, 2, 6> rows = Eigen::Matrix<double, 2, 6>::Zero();
  explicit ZmpRows(const Vec2& p) {
    rows(0, 0) = 1.0;
    rows(0, 5) = -p.y();
    rows(1, 1) = 1.0;
    rows(1, 5) = p.x();
  }
};

// The floor's wrench on the controller's model for the actuated accelerations qdd: the root's
// need at q̈ = 0 plus each joint's subtree wrench per unit q̈ (forward_dynamics.hpp).
Vec6 model_floor_wrench(const SupportTree& tree, const ForwardDynamicsData& d, const VecA& qdd) {
  Vec6 w = d.bias[0];
  for (int a = 0; a < kActuated; ++a) w += d.column[tree.dof_of[a]] * qdd[a];
  return w;
}

// The waist's accelerations for which the model's ZMP is at p, the legs' being those of qdd:
// M q̈_w = -rows (w_legs), M_kj = rows_k . column of waist joint j. False when M is singular.
bool waist_for_zmp(const SupportTree& tree, const ForwardDynamicsData& d, const Vec2& p, VecA& qdd) {
  const ZmpRows zmp(p);
  for (int j : kWaistJoints) qdd[j] = 0.0;
  const Vec2 rhs = -zmp.rows * model_floor_wrench(tree, d, qdd);
  Mat2 M;
  for (int k = 0; k < 2; ++k) M.col(k) = zmp.rows * d.column[tree.dof_of[kWaistJoints[k]]];
  const double det = M.determinant();
  if (!(std::abs(det) > 1e-12 * M.cwiseAbs().maxCoeff() * M.cwiseAbs().maxCoeff())) return false;
  const Vec2 waist = M.inverse() * rhs;
  for (int k = 0; k < 2; ++k) qdd[kWaistJoints[k]] = waist[k];
  return waist.allFinite();
}

// p clamped into the sole less the margin (a box about the sole's centre).
Vec2 inside_sole(const Vec2& p, const Sole& sole, double margin) {
  const double a = 0.5 * sole.length - margin, b = 0.5 * sole.width - margin;
  return {std::clamp(p.x(), -a, a), std::clamp(p.y(), -b, b)};
}

}  // namespace

bool balance_command(const SupportTree& tree, const ForwardDynamicsData& d, const Sole& sole, const NominalPoint& ref,
                     const VecA& q, const VecA& qd, const BalanceSensing& sensing, const BalanceGains& gains,
                     BalanceCommand& out) {
  // The legs: q̈ = q̈_ref + w^2 e + 2 zeta w ė, e = q_ref - q.
  const double wl = 2.0 * M_PI * gains.leg_frequency, wt = 2.0 * M_PI * gains.trunk_frequency;
  for (int j : kLegJoints)
    out.qdd[j] = ref.qdd[j] + wl * wl * (ref.q[j] - q[j]) + 2.0 * gains.leg_damping * wl * (ref.qd[j] - qd[j]);
  // The waist: the accelerations that put the sensed ZMP on the schedule, plus its own PD.
  if (!waist_for_zmp(tree, d, ref.zmp - sensing.zmp_offset, out.qdd)) return false;
  for (int j : kWaistJoints)
    out.qdd[j] += wt * wt * (ref.q[j] - q[j]) + 2.0 * gains.trunk_damping * wt * (ref.qd[j] - qd[j]);
  // Where that puts the sensed ZMP; past the margin, at the margin instead.
  const Vec6 w = model_floor_wrench(tree, d, out.qdd);
  if (!(w[5] > 0.0)) return false;  // the floor would have to pull
  const Vec2 sensed = zmp_from_floor_wrench(w) + sensing.zmp_offset;
  out.zmp = inside_sole(sensed, sole, gains.sole_margin);
  out.saturated = out.zmp != sensed;
  if (out.saturated && !waist_for_zmp(tree, d, out.zmp - sensing.zmp_offset, out.qdd)) return false;
  out.torque = d.H_aa * out.qdd + actuated(tree, d.h);  // equation 1, P = H q̈ + h
  return out.torque.allFinite();
}

}  // namespace bopbop
