#include "forward_dynamics.hpp"

#include <cmath>

namespace bopbop {

namespace {

const Vec3 kG(0.0, 0.0, -kGravity);

// The paper's stages 1 to 3 (kinematics.hpp: link_frames, link_inertias, link_accelerations at
// q̈ = 0) fused in one pass from the floor to the tips, as the forward dynamics runs them four
// times a motion cycle; the tests hold the result to the paper's H and h:
//   R_j = R_p R_placement Rot(e_j, q_j),  Z_j = Z_p + R_p d_j,  C_j = Z_j + R_j c_j,  J_j = R_j J R_j^T
//   w_j = w_p + e_j q̇_j,  alpha_j = alpha_p + w_p x e_j q̇_j
//   a_Zj = a_Zp + alpha_p x r + w_p x (w_p x r)  (r = Z_j - Z_p),  a_Cj = a_Zj + alpha_j x c + w_j x (w_j x c)
void link_kinematics(const SupportTree& tree, const VecN& q, const VecN& qd, TreeKinematics& kin) {
  for (int j = 0; j < kDof; ++j) {
    const TreeBody& b = tree.body[j];
    LinkState& s = kin.link[j];
    static const LinkState kFloor{};  // the support-foot frame: still, at the origin
    const LinkState& p = b.parent >= 0 ? kin.link[b.parent] : kFloor;
    const Vec3 r = p.R * b.placement.translation();
    const Mat3 R_joint = p.R * b.placement.linear();
    s.origin = p.origin + r;
    s.axis = R_joint * b.axis;
    s.R = rotate(R_joint, b.axis, q[j]);
    const Vec3 c = s.R * b.inertia.com;
    s.com = s.origin + c;
    const bool massless = b.inertia.mass == 0.0 && b.inertia.rotational.isZero(0.0);  // floor roll, waist
    s.inertia = massless ? Mat3::Zero() : Mat3(s.R * b.inertia.rotational * s.R.transpose());
    const Vec3 w_e = s.axis * qd[j];
    s.omega = p.omega + w_e;
    s.alpha = p.alpha + p.omega.cross(w_e);
    s.acc_origin = p.acc_origin + p.alpha.cross(r) + p.omega.cross(p.omega.cross(r));
    s.acc_com = s.acc_origin + s.alpha.cross(c) + s.omega.cross(s.omega.cross(c));
  }
}

// Each body's own share: its mass, first moment and rotational inertia about the origin, and
// the wrench it needs at q̈ = 0 (equations 2 to 4 with the opposite sign: what must act on it,
// not its inertial reaction):  f_j = m_j (a_Cj - g),  n_j = J_j alpha_j + w_j x J_j w_j + C_j x f_j.
void own_shares(const SupportTree& tree, ForwardDynamicsData& d) {
  for (int j = 0; j < kDof; ++j) {
    const LinkState& s = d.kin.link[j];
    const double m = tree.body[j].inertia.mass;
    const Vec3 f = m * (s.acc_com - kG);
    const Vec3 n = s.inertia * s.alpha + s.omega.cross(s.inertia * s.omega) + s.com.cross(f);
    d.bias[j] << n, f;
    ForwardDynamicsData::Composite& c = d.composite[j];
    c.mass = m;
    c.moment = m * s.com;
    c.K = s.inertia + m * (s.com.squaredNorm() * Mat3::Identity() - s.com * s.com.transpose());
    d.axis[j] << s.axis, s.origin.cross(s.axis);
  }
}

// A push is a wrench the robot does not have to supply: [C x f; f] comes off the body's need.
void subtract_push(const ExternalForce& push, ForwardDynamicsData& d) {
  if (push.body >= 0) d.bias[push.body] -= external_wrench(d, push);
}

// Subtree sums, tips first (parent < child): composite_p += composite_j, bias_p += bias_j.
void subtree_sums(const SupportTree& tree, ForwardDynamicsData& d) {
  for (int j = kDof - 1; j > 0; --j) {
    const int p = tree.body[j].parent;
    if (p < 0) continue;
    d.composite[p].mass += d.composite[j].mass;
    d.composite[p].moment += d.composite[j].moment;
    d.composite[p].K += d.composite[j].K;
    d.bias[p] += d.bias[j];
  }
}

// Equation 7 by subtrees: joint i carries the subtree of i, so
//   h_i = s_i . bias_i                       (= e_i . moment about Z_i of the subtree's need)
//   H_ki = s_k . (composite_i s_i)           for k = i and every ancestor k of i,
// kept for the actuated joints only (the pseudo-joints are held: their rows are the floor's).
void mass_matrix_and_bias(const SupportTree& tree, ForwardDynamicsData& d) {
  d.H_aa.setZero();  // joints on different chains (a leg and the trunk) do not couple
  for (int i = 0; i < kDof; ++i) {
    d.h[i] = d.axis[i].dot(d.bias[i]);
    const int a = tree.body[i].actuated;
    if (a < 0) continue;  // a held pseudo-joint: no column (its q̈ is 0)
    const ForwardDynamicsData::Composite& c = d.composite[i];
    const Vec3 e = d.axis[i].head<3>(), v = d.axis[i].tail<3>();
    d.column[i] << c.K * e + c.moment.cross(v), c.mass * v - c.moment.cross(e);
    for (int k = i; k >= 0 && tree.body[k].actuated >= 0; k = tree.body[k].parent) {
      const int b = tree.body[k].actuated;
      d.H_aa(a, b) = d.H_aa(b, a) = d.axis[k].dot(d.column[i]);
    }
  }
}

// H_aa = L L^T (Cholesky-Banachiewicz, row by row), with the reciprocals of L's diagonal kept so
// that the solve divides nothing: false unless positive definite.
bool cholesky(const MatA& H, MatA& L, VecA& inverse_diagonal) {
  for (int i = 0; i < kActuated; ++i) {
    for (int j = 0; j < i; ++j) {
      double s = H(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s * inverse_diagonal[j];
    }
    double s = H(i, i);
    for (int k = 0; k < i; ++k) s -= L(i, k) * L(i, k);
    if (!(s > 0.0)) return false;  // NaN included
    L(i, i) = std::sqrt(s);
    inverse_diagonal[i] = 1.0 / L(i, i);
  }
  return true;
}

// x from L L^T x = b: forward substitution for y = L^-1 b, then back substitution.
VecA cholesky_solve(const MatA& L, const VecA& inverse_diagonal, const VecA& b) {
  VecA x;
  for (int i = 0; i < kActuated; ++i) {
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= L(i, k) * x[k];
    x[i] = s * inverse_diagonal[i];
  }
  for (int i = kActuated - 1; i >= 0; --i) {
    double s = x[i];
    for (int k = i + 1; k < kActuated; ++k) s -= L(k, i) * x[k];
    x[i] = s * inverse_diagonal[i];
  }
  return x;
}

}  // namespace

VecA actuated(const SupportTree& tree, const VecN& v) {
  VecA out;
  for (int j = 0; j < kActuated; ++j) out[j] = v[tree.dof_of[j]];
  return out;
}

bool held_foot_dynamics(const SupportTree& tree, const VecN& q, const VecN& qd, const ExternalForce& push,
                        ForwardDynamicsData& d) {
  link_kinematics(tree, q, qd, d.kin);  // stages 1 to 3 at q̈ = 0
  own_shares(tree, d);
  subtract_push(push, d);
  subtree_sums(tree, d);
  mass_matrix_and_bias(tree, d);
  return cholesky(d.H_aa, d.L, d.inverse_diagonal);
}

bool held_foot_accelerations(const SupportTree& tree, const VecA& P, const ForwardDynamicsData& d, VecN& qdd) {
  // H_aa q̈_a = P - h_a; the pseudo-joints are held (q̈ = 0 there).
  const VecA qdd_a = cholesky_solve(d.L, d.inverse_diagonal, P - actuated(tree, d.h));
  if (!qdd_a.allFinite()) return false;
  qdd.setZero();
  for (int a = 0; a < kActuated; ++a) qdd[tree.dof_of[a]] = qdd_a[a];
  return true;
}

Vec6 floor_wrench(const ForwardDynamicsData& d, const VecN& qdd) {
  Vec6 w = d.bias[0];  // body 0 (the floor-roll body) carries the whole robot
  for (int j = support_ankle; j < kDof; ++j) w += d.column[j] * qdd[j];  // the pseudo-joints' q̈ is 0
  return w;
}

Vec6 external_wrench(const ForwardDynamicsData& d, const ExternalForce& push) {
  Vec6 w = Vec6::Zero();
  if (push.body >= 0) w << d.kin.link[push.body].com.cross(push.force), push.force;
  return w;
}

VecA generalised_force(const SupportTree& tree, const ForwardDynamicsData& d, const ExternalForce& push) {
  VecA tau = VecA::Zero();
  if (push.body < 0) return tau;
  const Vec6 w = external_wrench(d, push);
  for (int k = push.body; k >= 0; k = tree.body[k].parent)
    if (tree.body[k].actuated >= 0) tau[tree.body[k].actuated] = d.axis[k].dot(w);
  return tau;
}

bool forward_dynamics(const SupportTree& tree, const VecN& q, const VecN& qd, const VecA& P, const ExternalForce& push,
                      VecN& qdd, ForwardDynamicsData& d) {
  if (!held_foot_dynamics(tree, q, qd, push, d) || !held_foot_accelerations(tree, P, d, qdd)) return false;
  d.floor_wrench = floor_wrench(d, qdd);
  return true;
}

}  // namespace bopbop
