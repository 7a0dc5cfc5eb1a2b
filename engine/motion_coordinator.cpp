#include "motion_coordinator.hpp"

#include "semi_inverse.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bopbop {

namespace {

// Two stops closer than this (s) are one: sub-steps shorter than it are not taken.
constexpr double kTimeEpsilon = 1e-9;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The quintic blend of an offset that starts at (d, v) and fades to rest at tau = 1:
//   H0 = 1 - 10 tau^3 + 15 tau^4 - 6 tau^5,  H1 = tau - 6 tau^3 + 8 tau^4 - 3 tau^5,
// H0(0) = 1, H1'(0) = 1, every other value and first and second derivative 0 at both ends.
double h0(double s) { return 1.0 - s * s * s * (10.0 - s * (15.0 - 6.0 * s)); }
double h0_rate(double s) { return -30.0 * s * s * (1.0 - s) * (1.0 - s); }
double h1(double s) { return s - s * s * s * (6.0 - s * (8.0 - 3.0 * s)); }
double h1_rate(double s) { return 1.0 - s * s * (18.0 - s * (32.0 - 15.0 * s)); }
double h0_acceleration(double s) { return -60.0 * s * (1.0 - s) * (1.0 - 2.0 * s); }
double h1_acceleration(double s) { return -12.0 * s * (1.0 - s) * (3.0 - 5.0 * s); }

// The tree's q and q̇: the held foot's locked angles, rate 0, and the actuated joints.
void tree_vectors(const SupportTree& tree, const VecA& q, const VecA& qd, const Vec2& floor, VecN& qt, VecN& qdt) {
  qt.setZero();
  qdt.setZero();
  qt[floor_roll] = floor[0];
  qt[floor_pitch] = floor[1];
  for (int j = 0; j < kActuated; ++j) {
    qt[tree.dof_of[j]] = q[j];
    qdt[tree.dof_of[j]] = qd[j];
  }
}

}  // namespace

const char* walk_state_name(WalkState state) {
  switch (state) {
    case WalkState::walking: return "walking";
    case WalkState::falling: return "falling";
    case WalkState::fallen: return "fallen";
  }
  return "";
}

MotionCoordinator::MotionCoordinator(const Model& model, const World& world, std::shared_ptr<const Solution> gait,
                                     OnlineSettings settings, const Model* simulated)
    : model_(simulated ? simulated : &model),
      controller_model_(simulated ? &model : nullptr),
      world_(world),
      settings_(settings),
      omega_(2.0 * M_PI * settings.gains.frequency) {
  check_range("motion_rate", settings.rate, OnlineSettings::kRate, "Hz");
  const std::size_t n_links = model.links.size();
  for (Side side : {Side::right, Side::left}) {
    const SupportTree& t = model.support_tree(side);
    std::vector<Carrier>& c = carrier_[static_cast<int>(side)];
    c.assign(n_links, Carrier{});
    for (int j = 0; j < kDof; ++j)
      if (t.body[j].link >= 0) c[t.body[j].link] = {j, t.body[j].link_in_body};
    // The pen is the one link on a fixed joint (from the trunk): no tree body of its own.
    for (std::size_t l = 0; l < n_links; ++l)
      if (c[l].body < 0 && model.links[l].name == kPenLink)
        c[l] = {c[model.pen_link].body, c[model.pen_link].in_body * model.pen};
    for (std::size_t l = 0; l < n_links; ++l)
      if (c[l].body < 0) throw std::logic_error("link " + model.links[l].name + " is carried by no tree body");
    sole_centre_[static_cast<int>(side)] =
        Vec3(model.sole.centre.x(), lateral_sign(side) * model.sole.centre.y(), model.sole.centre.z());
  }
  // Held-foot pitch p turns the whole support leg: the shank keeps its nominal absolute pitch
  // when the support ankle's angle changes by -p e_floor,y / e_ankle,y (= p for BopBop).
  const SupportTree& right = model.support_tree(Side::right);
  ankle_compensation_ = -right.body[floor_pitch].axis.y() / right.body[support_ankle].axis.y();
  boundary_.before.resize(n_links);
  boundary_.after.resize(n_links);
  start(std::make_shared<const Nominal>(std::move(gait)));
}

void MotionCoordinator::start(std::shared_ptr<const Nominal> gait) {
  gait_ = std::move(gait);
  const Samples& s = gait_->solution()->samples;
  cycles_ = 0;
  time_ = step_start_ = 0.0;
  step_ = 0;
  support_ = Side::right;
  segment_ = 0;
  q_ = to_vec(s.q[0]);
  qd_ = to_vec(s.qd[0]);
  floor_.setZero();
  origin_.setZero();
  blend_ = Blend{};
  push_force_.setZero();
  push_end_ = -kInfinity;
  sensing_ = BalanceSensing{};
  external_ = ExternalTorque{};
  sensor_error_ = SensorError{};
  plan_.clear();
  walk_ = WalkState::walking;
  fall_.reset();
  topple_.reset();
  boundary_.time = -1.0;
  sample();
}

void MotionCoordinator::set_gait(const std::vector<std::shared_ptr<const Solution>>& plan) {
  if (plan.empty()) throw ParameterError("gait", "a gait change needs at least one gait");
  std::deque<std::shared_ptr<const Nominal>> nominals;
  for (const auto& gait : plan) nominals.push_back(std::make_shared<const Nominal>(gait));
  plan_ = std::move(nominals);
}

void MotionCoordinator::push(const Vec3& force, double duration) {
  push_force_ = force;
  push_end_ = time_ + duration;
  sample_fresh_ = false;  // the next step's first stage feels the push
}

void MotionCoordinator::set_sensor_error(const SensorError& error) {
  sensor_error_ = error;
  sample_fresh_ = false;  // the last sample's q̈ was for the torques of the readings before
}

void MotionCoordinator::set_external(const ExternalTorque& command) {
  external_ = command;
  sample_fresh_ = false;  // the last sample's q̈ was for the torques before
}

void MotionCoordinator::simulate(const Model* simulated) {
  const Model* model = controller_model_ ? controller_model_ : model_;
  model_ = simulated ? simulated : model;
  controller_model_ = simulated ? model : nullptr;
  sample_fresh_ = false;  // the last sample's q̈ was the other robot's
}

void MotionCoordinator::reset() { start(std::shared_ptr<const Nominal>(gait_)); }

void MotionCoordinator::restart(std::shared_ptr<const Solution> gait) {
  start(std::make_shared<const Nominal>(std::move(gait)));
}

void MotionCoordinator::stop(Fall::Cause cause, const std::string& what) {
  if (!fallen()) end_walk(cause, what);
}

void MotionCoordinator::end_walk(Fall::Cause cause, const std::string& what) {
  fall_over(other_fall(cause, support_, what, com_over_sole(), model_->sole, sole_corners(support_), time_));
}

const std::string& MotionCoordinator::reason() const {
  static const std::string kWalking;
  return fall_ ? fall_->message : kWalking;
}

// The walk ends: the robot, rigid from now on, turns over the sole's edge (fall.hpp).
void MotionCoordinator::fall_over(const Fall& fall) {
  fall_ = fall;
  walk_ = WalkState::falling;
  std::vector<Pose> poses;
  world_poses(poses);
  if (!q_.allFinite() || !qd_.allFinite()) {  // nothing to turn: it stops where it was
    walk_ = WalkState::fallen;
    return;
  }
  const Vec2 towards = fall.cause == Fall::Cause::zmp_left_sole ? zmp_ : com_over_sole();
  topple_.emplace(*model_, world_, poses, edge_towards(sole_corners(support_), support_, towards, model_->sole),
                  support_);
  qd_.setZero();  // the joints lock
  qdd_.setZero();
  torque_.setZero();
  feedback_.setZero();
}

// Falling: 1 / rate of the turn over the edge; the time stops once the robot lies still.
void MotionCoordinator::topple_cycle() {
  if (walk_ == WalkState::fallen) return;
  if (!topple_->advance(1.0 / settings_.rate)) walk_ = WalkState::fallen;
  ++cycles_;
  time_ = static_cast<double>(cycles_) / settings_.rate;
}

Vec2 MotionCoordinator::com_over_sole() const {
  const Vec3 c = com_world() - origin_;
  return {c.x(), c.y()};
}

// One cycle of 1 / rate, cut where the feed-forward or the tree changes: at a ZMP breakpoint (the
// torques jump), at the step boundary (the support foot changes) and at the end of a push.
void MotionCoordinator::cycle() {
  if (fallen()) return topple_cycle();
  const double t_end = static_cast<double>(cycles_ + 1) / settings_.rate;  // k h, never accumulated
  double t = time_;
  while (!fallen() && t < t_end) {
    const double step_end = step_start_ + gait_->period();
    const double segment_end =
        segment_ + 1 < gait_->segments() ? step_start_ + gait_->segment_end(segment_) : kInfinity;
    const bool pushed = push_end_ > t;
    double stop = std::min({t_end, step_end, segment_end, pushed ? push_end_ : kInfinity});
    if (t_end - stop < kTimeEpsilon) stop = t_end;
    if (stop - t >= kTimeEpsilon) substep(t - step_start_, stop - t, pushed);
    t = stop;
    if (std::abs(stop - segment_end) < kTimeEpsilon) {
      ++segment_;
      sample_fresh_ = false;
    }
    if (!fallen() && std::abs(stop - step_end) < kTimeEpsilon) step_boundary(stop);
  }
  ++cycles_;
  time_ = t_end;
  if (!fallen()) sample();
}

// Classical fourth-order Runge-Kutta on [q; q̇] over one piece where the feed-forward is smooth
// (stages at t, t + dt/2, t + dt; the last on this piece's side of a breakpoint).
void MotionCoordinator::substep(double t, double dt, bool pushed) {
  VecA a1, a2, a3, a4, torque;
  NominalPoint ref;
  const auto f = [&](const VecA& q, const VecA& qd, VecA& qdd) {
    return evaluate(ref, pushed, q, qd, stage_, qdd, torque, nullptr, nullptr);
  };
  bool ok = true;
  if (sample_fresh_) {
    a1 = qdd_;
  } else {
    reference_at(t, segment_, ref);
    ok = f(q_, qd_, a1);
  }
  reference_at(t + 0.5 * dt, segment_, ref);
  const VecA q2 = q_ + 0.5 * dt * qd_, qd2 = qd_ + 0.5 * dt * a1;
  ok = ok && f(q2, qd2, a2);
  const VecA q3 = q_ + 0.5 * dt * qd2, qd3 = qd_ + 0.5 * dt * a2;
  ok = ok && f(q3, qd3, a3);
  reference_at(t + dt, segment_, ref);
  const VecA q4 = q_ + dt * qd3, qd4 = qd_ + dt * a3;
  ok = ok && f(q4, qd4, a4);
  sample_fresh_ = false;
  if (!ok) {
    time_ = step_start_ + t;
    end_walk(Fall::Cause::non_finite, "its motion became non-finite");
    return;
  }
  q_ += dt / 6.0 * (qd_ + 2.0 * qd2 + 2.0 * qd3 + qd4);
  qd_ += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
}

// q̈ for the reference `ref` (the nominal at the stage's time): the controller's torques on its
// model (which knows no push, nor how the simulated robot differs from the model), then the
// plant, H_aa q̈ = P - h + J^T w_push with the foot held; the floor's wrench (less the push's:
// the floor supplies the rest) and the controller's ZMP when asked.
bool MotionCoordinator::evaluate(const NominalPoint& ref, bool pushed, const VecA& q, const VecA& qd,
                                 ForwardDynamicsData& d, VecA& qdd, VecA& torque, Vec6* floor,
                                 Vec2* commanded_zmp) const {
  const SupportTree& tr = tree();
  VecN qt, qdt, qdd_tree;
  tree_vectors(tr, q, qd, floor_, qt, qdt);
  if (!held_foot_dynamics(tr, qt, qdt, ExternalForce{}, d)) return false;
  if (controller_model_) {  // the controller's H and h are its model's, not the simulated robot's
    ForwardDynamicsData believed;
    if (!held_foot_dynamics(controller_tree(), qt, qdt, ExternalForce{}, believed)) return false;
    if (!control_torques(ref, q, qd, believed, torque, commanded_zmp)) return false;
  } else if (!control_torques(ref, q, qd, d, torque, commanded_zmp)) {
    return false;
  }
  const ExternalForce push = pushed ? ExternalForce{tr.dof_of[waist_roll], push_force_} : ExternalForce{};  // the trunk
  if (!held_foot_accelerations(tr, torque + generalised_force(tr, d, push), d, qdd_tree)) return false;
  qdd = actuated(tr, qdd_tree);
  if (floor) *floor = bopbop::floor_wrench(d, qdd_tree) - external_wrench(d, push);
  return true;
}

// The torques of settings_.control at the state of `d` (the solved ones alone when an external
// controller has switched the feedback off), plus what the external controller adds.
bool MotionCoordinator::control_torques(const NominalPoint& ref, const VecA& q_true, const VecA& qd_true,
                                        const ForwardDynamicsData& d, VecA& torque, Vec2* commanded_zmp) const {
  const Control control = external_.feedback ? settings_.control : Control::open_loop;
  const VecA q = q_true + sensor_error_.q, qd = qd_true + sensor_error_.qd;  // what the sensors read
  switch (control) {
    case Control::open_loop: torque = ref.torque; break;
    case Control::tracking: {
      const double w = omega_, zeta = settings_.gains.damping;
      torque = ref.torque +
               d.H_aa * (w * w * (ref.q - q) + 2.0 * zeta * w * (ref.qd - qd));  // P_ff + H_aa (w^2 e + 2 zeta w ė)
      break;
    }
    case Control::balance: {
      BalanceCommand command;
      if (!balance_command(controller_tree(), d, model_->sole, ref, q, qd, sensing_, settings_.balance, command))
        return false;
      torque = command.torque;
      if (commanded_zmp) *commanded_zmp = command.zmp;
      break;
    }
  }
  if (commanded_zmp && control != Control::balance) *commanded_zmp = ref.zmp;
  torque += external_.added;
  return true;
}

// The nominal of the current step (mirrored for the left foot), the held foot's pitch taken up
// by the support ankle, and the blend's fading offset.
void MotionCoordinator::reference_at(double t, int segment, NominalPoint& out) const {
  gait_->at(t, segment, support_, out);
  out.q[ankle_of(support_)] += ankle_compensation_ * floor_[1];
  if (t < blend_.duration) {
    const double D = blend_.duration, s = t / D;
    out.q += h0(s) * blend_.dq + D * h1(s) * blend_.dv;
    out.qd += h0_rate(s) / D * blend_.dq + h1_rate(s) * blend_.dv;
    out.qdd += h0_acceleration(s) / (D * D) * blend_.dq + h1_acceleration(s) / D * blend_.dv;
  }
}

NominalPoint MotionCoordinator::reference() const {
  NominalPoint out;
  reference_at(step_time(), segment_, out);
  return out;
}

// The state at time(): torques, q̈, the floor's wrench and the ZMP from it, and the checks that
// end the walk: the floor cannot pull, and the ZMP must stay on the sole (paper section 2.2.1).
void MotionCoordinator::sample() {
  const bool pushed = push_end_ > time_;
  NominalPoint ref;
  reference_at(step_time(), segment_, ref);
  if (!q_.allFinite() || !qd_.allFinite() ||
      !evaluate(ref, pushed, q_, qd_, current_, qdd_, torque_, &floor_wrench_, &commanded_zmp_)) {
    end_walk(Fall::Cause::non_finite, "its motion became non-finite");
    return;
  }
  if (settings_.control == Control::balance && external_.feedback) {
    // The controller reads the sole: what it sensed against what it meant is a disturbance it
    // does not model (a push). It corrects for it from this sample on, so the ZMP that counts is
    // the one of the corrected torques; the one before held for less than a motion cycle, in
    // which the foot could rock on its edge by a negligible angle (docs/online.md, "Balance").
    sensing_.zmp_offset += zmp_from_floor_wrench(floor_wrench_) + sensor_error_.zmp - commanded_zmp_;
    if (!evaluate(ref, pushed, q_, qd_, current_, qdd_, torque_, &floor_wrench_, &commanded_zmp_))
      return end_walk(Fall::Cause::non_finite, "its motion became non-finite");
  }
  sample_fresh_ = true;
  feedback_ = torque_ - ref.torque;
  zmp_ = zmp_from_floor_wrench(floor_wrench_);
  const double fz = floor_wrench_[5];
  if (!(fz > 0.0)) {
    std::ostringstream what;  // only when it falls: a sample allocates nothing otherwise
    what << "the " << side_name(support_)
         << " foot lifted off the floor (the floor would have had to pull it down with " << -fz << " N)";
    return end_walk(Fall::Cause::foot_lifted, what.str());
  }
  if (!model_->sole.contains(zmp_.x(), zmp_.y()))
    return fall_over(zmp_fall(support_, zmp_, model_->sole, sole_corners(support_), time_));
  if (std::abs(q_[waist_pitch]) >= kFallen || std::abs(q_[waist_roll]) >= kFallen) {
    std::ostringstream what;
    what << "its trunk fell over (waist pitch " << q_[waist_pitch] << " rad, roll " << q_[waist_roll] << " rad)";
    end_walk(Fall::Cause::trunk_over, what.str());
  }
}

// Support changes feet: the swing foot is held where it landed (its sole centre becomes the
// support-foot frame's origin, its tilt the pseudo-joints' locked angles), so no link moves.
void MotionCoordinator::step_boundary(double t) {
  TreeKinematics kin;
  kinematics(kin);
  const Side next_support = other(support_);
  const Pose foot = world_pose(kin, support_, model_->foot[static_cast<int>(next_support)]);
  const Vec3 next_origin = foot * sole_centre_[static_cast<int>(next_support)];
  // The foot frame at zero pseudo-joint angles is parallel to the world: R = R_x(roll) R_y(pitch).
  const Mat3& R = foot.linear();
  const Vec2 next_floor(std::atan2(R(2, 1), R(1, 1)), std::atan2(R(0, 2), R(0, 0)));
  const double height = next_origin.z() - world_.ground_height(next_origin.x(), next_origin.y());
  if (std::abs(height) > kLandingHeight || next_floor.cwiseAbs().maxCoeff() > kLandingTilt) {
    std::ostringstream what;
    what << "the " << side_name(next_support) << " foot landed " << height * 1000.0 << " mm above the ground, tilted "
         << next_floor[0] << " rad in roll and " << next_floor[1] << " rad in pitch";
    time_ = t;
    return end_walk(Fall::Cause::bad_landing, what.str());
  }
  record(kin, boundary_.before);

  NominalPoint old_end, new_start;
  reference_at(gait_->period(), gait_->segments() - 1, old_end);
  if (!plan_.empty()) {
    gait_ = std::move(plan_.front());
    plan_.pop_front();
  }

  support_ = next_support;
  floor_ = next_floor;
  origin_ = next_origin;
  step_start_ = t;
  segment_ = 0;
  ++step_;
  blend_ = Blend{};
  reference_at(0.0, 0, new_start);
  blend_ = {old_end.q - new_start.q, old_end.qd - new_start.qd, gait_->period()};
  sample_fresh_ = false;

  kinematics(kin);  // the same state on the new tree
  record(kin, boundary_.after);
  boundary_.time = t;
}

Pose MotionCoordinator::world_pose(const TreeKinematics& kin, Side support, int link) const {
  const Carrier& c = carrier_[static_cast<int>(support)][link];
  Pose body = Pose::Identity();
  body.linear() = kin.link[c.body].R;
  body.translation() = origin_ + kin.link[c.body].origin;
  return body * c.in_body;
}

void MotionCoordinator::record(const TreeKinematics& kin, std::vector<Pose>& out) const {
  out.resize(model_->links.size());
  for (std::size_t l = 0; l < out.size(); ++l) out[l] = world_pose(kin, support_, static_cast<int>(l));
}

void MotionCoordinator::kinematics(TreeKinematics& kin) const {
  VecN qt, qdt;
  tree_vectors(tree(), q_, qd_, floor_, qt, qdt);
  link_frames(tree(), qt, kin);
}

void MotionCoordinator::world_poses(std::vector<Pose>& out) const {
  if (topple_) return topple_->poses(out);
  TreeKinematics kin;
  kinematics(kin);
  record(kin, out);
}

Vec3 MotionCoordinator::com_world() const {
  if (topple_) return topple_->com();
  TreeKinematics kin;
  kinematics(kin);
  Vec3 com = Vec3::Zero();
  for (int j = 0; j < kDof; ++j) com += tree().body[j].inertia.mass * kin.link[j].com;
  return origin_ + com / model_->mass;
}

Pose MotionCoordinator::trunk_pose() const {
  if (topple_) {
    std::vector<Pose> poses;
    topple_->poses(poses);
    return poses[model_->trunk];
  }
  TreeKinematics kin;
  kinematics(kin);
  return world_pose(kin, support_, model_->trunk);
}

Vec3 MotionCoordinator::trunk_angular_velocity() const {
  if (fallen()) return Vec3::Zero();
  const SupportTree& tr = tree();
  VecN qt, qdt;
  tree_vectors(tr, q_, qd_, floor_, qt, qdt);
  TreeKinematics kin;
  link_frames(tr, qt, kin);
  link_accelerations(tr, qdt, VecN::Zero(), kin);
  return kin.link[tr.dof_of[waist_roll]].omega;  // the trunk is the body on the waist's roll joint
}

SoleCorners MotionCoordinator::sole_corners(Side foot) const {
  TreeKinematics kin;
  kinematics(kin);
  const Pose pose = world_pose(kin, support_, model_->foot[static_cast<int>(foot)]);
  const Vec3 c = sole_centre_[static_cast<int>(foot)];
  const double a = 0.5 * model_->sole.length, b = 0.5 * model_->sole.width;
  return {pose * (c + Vec3(a, b, 0)), pose * (c + Vec3(a, -b, 0)), pose * (c + Vec3(-a, -b, 0)),
          pose * (c + Vec3(-a, b, 0))};
}

}  // namespace bopbop
