#include "fall.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace bopbop {

namespace {

const Vec3 kUp = Vec3::UnitZ();
constexpr double kClearOfGround = 0.02;  // m: a part this close to the ground when the robot tips is on it
constexpr double kNudge = 0.1;           // rad/s: the rate a fall starts with beyond what it needs

std::string at_time(double t) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << " at t = " << t << " s";
  return out.str();
}

// The horizontal part of v, unit (v itself if it has none).
Vec3 horizontal_unit(const Vec3& v) {
  const Vec3 h(v.x(), v.y(), 0.0);
  return h.norm() > 0.0 ? Vec3(h.normalized()) : v.normalized();
}

}  // namespace

const char* cause_name(Fall::Cause cause) {
  switch (cause) {
    case Fall::Cause::zmp_left_sole: return "zmp_left_sole";
    case Fall::Cause::foot_lifted: return "foot_lifted";
    case Fall::Cause::trunk_over: return "trunk_over";
    case Fall::Cause::bad_landing: return "bad_landing";
    case Fall::Cause::stumbled: return "stumbled";
    case Fall::Cause::non_finite: return "non_finite";
  }
  return "";
}

// The sole's frame is the foot's: corners front-left (+a, +b), front-right (+a, -b), back-right
// (-a, -b), back-left (-a, +b). +y is the robot's left, so the outer edge of the right foot is at
// -b and the left foot's at +b.
SoleEdge edge_towards(const SoleCorners& corners, Side foot, const Vec2& p, const Sole& sole) {
  const double a = 0.5 * sole.length, b = 0.5 * sole.width;
  SoleEdge edge;
  if (std::abs(p.x()) / a >= std::abs(p.y()) / b) {
    const bool toe = p.x() >= 0.0;
    edge.from = toe ? corners[0] : corners[2];
    edge.to = toe ? corners[1] : corners[3];
    edge.name = toe ? "toe" : "heel";
    edge.direction = toe ? "forwards" : "backwards";
  } else {
    const bool left = p.y() >= 0.0;
    edge.from = left ? corners[3] : corners[1];
    edge.to = left ? corners[0] : corners[2];
    edge.name = left == (foot == Side::left) ? "outer edge" : "inner edge";
    edge.direction = left ? "to its left" : "to its right";
  }
  const Vec3 centre = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
  edge.outward = horizontal_unit(0.5 * (edge.from + edge.to) - centre);
  return edge;
}

Fall zmp_fall(Side foot, const Vec2& zmp, const Sole& sole, const SoleCorners& corners, double time) {
  const SoleEdge edge = edge_towards(corners, foot, zmp, sole);
  Fall f;
  f.cause = Fall::Cause::zmp_left_sole;
  f.foot = foot;
  f.edge = edge.name;
  f.direction = edge.direction;
  f.beyond = edge.name == "toe" || edge.name == "heel" ? std::abs(zmp.x()) - 0.5 * sole.length
                                                       : std::abs(zmp.y()) - 0.5 * sole.width;
  f.time = time;
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << "BopBop fell " << f.direction << ": the ZMP left the " << side_name(foot)
      << " sole across its " << f.edge << ", " << f.beyond * 1000.0 << " mm beyond it" << at_time(time);
  f.message = out.str();
  return f;
}

Fall other_fall(Fall::Cause cause, Side foot, const std::string& what, const Vec2& towards, const Sole& sole,
                const SoleCorners& corners, double time) {
  const SoleEdge edge = edge_towards(corners, foot, towards, sole);
  Fall f;
  f.cause = cause;
  f.foot = foot;
  f.edge = edge.name;
  f.direction = edge.direction;
  f.time = time;
  f.message = "BopBop fell " + f.direction + ": " + what + at_time(time);
  return f;
}

// ---- Topple -------------------------------------------------------------------------------------

Topple::Topple(const Model& model, const World& world, const std::vector<Pose>& poses, const SoleEdge& edge,
               Side support)
    : model_(model), world_(world), start_(poses) {
  point_ = 0.5 * (edge.from + edge.to);
  // u = z x n: a positive turn about u takes a point above the edge towards n, the outward normal.
  axis_ = kUp.cross(edge.outward).normalized();
  Vec3 moment = Vec3::Zero();
  for (std::size_t l = 0; l < poses.size(); ++l) {
    const Inertia& in = model.links[l].inertia;
    const Vec3 c = poses[l] * in.com;
    const Mat3 R = poses[l].linear();
    const Vec3 r = c - point_, r_perp = r - r.dot(axis_) * axis_;
    inertia_ += axis_.dot(R * in.rotational * R.transpose() * axis_) + in.mass * r_perp.squaredNorm();
    moment += in.mass * c;
    mass_ += in.mass;
  }
  com_start_ = moment / mass_;
  // The parts that can meet the ground: not the support foot (it turns on its edge), nor a part
  // already on the ground when it tipped (the swing foot at lift-off or touch-down).
  falls_.resize(poses.size());
  for (std::size_t l = 0; l < poses.size(); ++l)
    falls_[l] = static_cast<int>(l) != model.foot[static_cast<int>(support)] &&
                height_above_ground(Pose::Identity(), l) >= kClearOfGround;
  // Not yet past the edge: the rate whose kinetic energy lifts the centre of mass over it,
  // (1/2) I θ̇^2 = M g (|r_perp| - r_z), and a little more.
  const Vec3 r = com_start_ - point_, r_perp = r - r.dot(axis_) * axis_;
  const double rise = r_perp.norm() - r_perp.dot(kUp);
  rate_ = std::sqrt(2.0 * mass_ * kGravity * std::max(0.0, rise) / inertia_) + kNudge;
  if (edge.outward.dot(r_perp) > 0.0) rate_ = kNudge;  // the weight already tips it outwards
}

Pose Topple::turned() const {
  Pose turn = Pose::Identity();
  turn.linear() = Eigen::AngleAxisd(angle_, axis_).toRotationMatrix();
  turn.translation() = point_ - turn.linear() * point_;
  return turn;
}

double Topple::height_above_ground(const Pose& turn, std::size_t link) const {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Box& box : model_.links[link].visuals)
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 local(((corner & 1) ? 0.5 : -0.5) * box.size.x(), ((corner & 2) ? 0.5 : -0.5) * box.size.y(),
                       ((corner & 4) ? 0.5 : -0.5) * box.size.z());
      const Vec3 p = turn * (start_[link] * (box.origin * local));
      lowest = std::min(lowest, p.z() - world_.ground_height(p.x(), p.y()));
    }
  return lowest;
}

double Topple::lowest_point(const Pose& turn) const {
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t l = 0; l < start_.size(); ++l)
    if (falls_[l]) lowest = std::min(lowest, height_above_ground(turn, l));
  return lowest;
}

bool Topple::advance(double dt) {
  if (lying_) return false;
  // θ̈ = u . ((C - E) x M g) / I, the weight's moment about the edge.
  const Vec3 r = Eigen::AngleAxisd(angle_, axis_) * (com_start_ - point_);
  const double acceleration = axis_.dot(r.cross(Vec3(0.0, 0.0, -mass_ * kGravity))) / inertia_;
  rate_ += dt * acceleration;
  angle_ += dt * rate_;
  if (lowest_point(turned()) <= 0.0 || angle_ >= M_PI / 2) {
    lying_ = true;
    rate_ = 0.0;
  }
  return !lying_;
}

void Topple::poses(std::vector<Pose>& out) const {
  const Pose turn = turned();
  out.resize(start_.size());
  for (std::size_t l = 0; l < start_.size(); ++l) out[l] = turn * start_[l];
}

Vec3 Topple::com() const { return turned() * com_start_; }

}  // namespace bopbop
