#include "semi_inverse.hpp"

#include <cmath>
#include <sstream>

namespace bopbop {

TrunkSystem::TrunkSystem(const SupportTree& tree, const LegMotion& legs, const ZmpSchedule& schedule)
    : tree_(tree), legs_(legs), segments_(static_cast<int>(schedule.size())) {
  for (int i = 0; i < segments_; ++i) {
    breakpoint_[i] = schedule[i].until * legs.step_period();
    zmp_[i] = zmp_point(schedule[i], tree.support);
  }
}

const Vec3& TrunkSystem::zmp_at(double t) const {
  int i = 0;
  while (i < segments_ - 1 && !(t < breakpoint_[i])) ++i;
  return zmp_[i];
}

namespace {

// The tree's q, q̇, q̈ from the prescribed legs and the trunk's state; pseudo-joints still.
void assemble(const LegJoints& legs, const Vec2& qx, const Vec2& qxd, const Vec2& qxdd, VecN& q, VecN& qd, VecN& qdd) {
  q.setZero();
  qd.setZero();
  qdd.setZero();
  for (int k = 0; k < 6; ++k) {
    q[kPrescribed[k]] = legs.q[k];
    qd[kPrescribed[k]] = legs.qd[k];
    qdd[kPrescribed[k]] = legs.qdd[k];
  }
  for (int j = 0; j < 2; ++j) {
    q[kCompensating[j]] = qx[j];
    qd[kCompensating[j]] = qxd[j];
    qdd[kCompensating[j]] = qxdd[j];
  }
}

}  // namespace

void TrunkSystem::tree_state(double t, const Vec2& qx, const Vec2& qxd, const Vec2& qxdd, VecN& q, VecN& qd,
                             VecN& qdd) const {
  LegJoints legs;
  legs_.at(t, legs);
  assemble(legs, qx, qxd, qxdd, q, qd, qdd);
}

bool TrunkSystem::operator()(double t, const Vec2& qx, const Vec2& qxd, Vec2& qxdd) {
  ++evaluations_;
  if (!(qx.lpNorm<Eigen::Infinity>() < kFallen)) {  // NaN included
    std::ostringstream out;
    out << "the trunk falls over (waist pitch " << qx[0] << " rad, roll " << qx[1] << " rad at t = " << t << " s)";
    failure_ = out.str();
    return false;
  }
  // Only the waist bodies depend on the trunk's state: at the time of the previous call (the
  // perturbed copies of a sensitivity bundle) the legs' motion and kinematics are still here.
  const bool same_legs = t == kin_time_;
  if (!same_legs) legs_.at(t, legs_at_);
  VecN q, qd, qdd;
  assemble(legs_at_, qx, qxd, Vec2::Zero(), q, qd, qdd);  // q̈x = 0: equation 10 collects its terms in Phi
  const int begin = same_legs ? kCompensatingBodies.first : 0, end = same_legs ? kCompensatingBodies.second : kDof;
  link_frames(tree_, q, kin_, begin, end);
  link_accelerations(tree_, qd, qdd, kin_, begin, end);
  kin_time_ = t;
  zmp_equations(tree_, kin_, zmp_at(t), eq_);
  // Phi is singular when the trunk's accelerations cannot move the ZMP in some direction.
  const double det = eq_.Phi.determinant();
  if (!(std::abs(det) > 1e-12 * eq_.Phi.squaredNorm()) || !std::isfinite(det)) {
    std::ostringstream out;
    out << "the ZMP equations are singular (det Phi = " << det << ") at t = " << t << " s with waist pitch " << qx[0]
        << " rad, waist roll " << qx[1] << " rad";
    failure_ = out.str();
    return false;
  }
  qxdd = -eq_.Phi.inverse() * eq_.phi;  // 2 by 2: closed form
  return true;
}

}  // namespace bopbop
