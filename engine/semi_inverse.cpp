#include "semi_inverse.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

namespace bopbop {

TrunkSystem::TrunkSystem(const SupportTree& tree, const LegMotion& legs, const ZmpSchedule& schedule)
    : tree_(tree),
      legs_(legs),
      segments_(static_cast<int>(schedule.size())),
      pelvis_(tree.body[kCompensatingBodies.first].parent),
      remembered_t_(kRememberedInstants, std::numeric_limits<double>::quiet_NaN()),
      remembered_(new LegsAtInstant[kRememberedInstants]) {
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

std::size_t TrunkSystem::slot(double t) const {
  std::uint64_t bits;
  std::memcpy(&bits, &t, sizeof bits);
  constexpr int kShift = 64 - 11;  // log2(kRememberedInstants) = 11
  static_assert(kRememberedInstants == 1 << (64 - kShift));
  return static_cast<std::size_t>((bits * 0x9E3779B97F4A7C15ull) >> kShift);  // Fibonacci hashing
}

void TrunkSystem::prescribe_legs(double t) {
  LegJoints legs;
  legs_.at(t, legs, LegOutput::without_angles);  // the frames need cos q and sin q only
  for (int k = 0; k < 6; ++k) {
    cos_q_[kPrescribed[k]] = legs.cos_q[k];
    sin_q_[kPrescribed[k]] = legs.sin_q[k];
    qd_[kPrescribed[k]] = legs.qd[k];
    qdd_[kPrescribed[k]] = legs.qdd[k];
  }
  // The support leg up to the pelvis, then the swing leg hanging from it: no trunk body between.
  const auto [trunk_begin, trunk_end] = kCompensatingBodies;
  const Vec3& p = zmp_at(t);
  legs_moment_ = Vec3::Zero();
  for (const auto& [begin, end] : {std::pair{0, trunk_begin}, std::pair{trunk_end, kDof}}) {
    link_frames(tree_, cos_q_, sin_q_, kin_, begin, end);
    link_accelerations(tree_, qd_, qdd_, kin_, begin, end);
    legs_moment_ += zmp_moment(tree_, kin_, p, begin, end);
  }
  kin_time_ = t;
  const LinkState& pelvis = kin_.link[pelvis_];
  const std::size_t i = slot(t);
  remembered_t_[i] = t;
  remembered_[i] = {pelvis.R, pelvis.origin, pelvis.omega, pelvis.alpha, pelvis.acc_origin, legs_moment_};
}

// The legs' part at t from remembered_ if it is there (the other leg bodies of kin_ are left as
// they were: the trunk's bodies read only the pelvis).
bool TrunkSystem::recall_legs(double t) {
  const std::size_t i = slot(t);
  if (!(remembered_t_[i] == t)) return false;
  const LegsAtInstant& s = remembered_[i];
  LinkState& pelvis = kin_.link[pelvis_];
  pelvis.R = s.R, pelvis.origin = s.origin, pelvis.omega = s.omega, pelvis.alpha = s.alpha;
  pelvis.acc_origin = s.acc_origin;
  legs_moment_ = s.moment;
  kin_time_ = t;
  return true;
}

bool TrunkSystem::operator()(double t, const Vec2& qx, const Vec2& qxd, Vec2& qxdd) {
  ++evaluations_;
  if (!(qx.lpNorm<Eigen::Infinity>() < kFallen)) {  // NaN included
    std::ostringstream out;
    out << "the trunk falls over (waist pitch " << qx[0] << " rad, roll " << qx[1] << " rad at t = " << t << " s)";
    failure_ = out.str();
    return false;
  }
  // Only the trunk's bodies depend on the trunk's state: at the time of the previous call (the
  // perturbed copies of a sensitivity bundle) the legs' part is still here, and at an instant an
  // earlier flow evaluated it is remembered.
  if (t == kin_time_ || recall_legs(t))
    ++legs_reused_;
  else
    prescribe_legs(t);
  for (int j = 0; j < 2; ++j) {
    cos_q_[kCompensating[j]] = std::cos(qx[j]);
    sin_q_[kCompensating[j]] = std::sin(qx[j]);
    qd_[kCompensating[j]] = qxd[j];  // and q̈x = 0: equation 10 collects its terms in Phi
  }
  const auto [begin, end] = kCompensatingBodies;
  link_frames(tree_, cos_q_, sin_q_, kin_, begin, end);
  link_accelerations(tree_, qd_, qdd_, kin_, begin, end);
  const Vec3& p = zmp_at(t);
  const Mat2 Phi = zmp_matrix(tree_, kin_, p, begin, end);
  const Vec2 phi = (legs_moment_ + zmp_moment(tree_, kin_, p, begin, end)).head<2>();
  // Phi is singular when the trunk's accelerations cannot move the ZMP in some direction.
  const double det = Phi.determinant();
  if (!(std::abs(det) > 1e-12 * Phi.squaredNorm()) || !std::isfinite(det)) {
    std::ostringstream out;
    out << "the ZMP equations are singular (det Phi = " << det << ") at t = " << t << " s with waist pitch " << qx[0]
        << " rad, waist roll " << qx[1] << " rad";
    failure_ = out.str();
    return false;
  }
  qxdd = -Phi.inverse() * phi;  // 2 by 2: closed form
  return true;
}

}  // namespace bopbop
