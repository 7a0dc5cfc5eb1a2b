#pragma once
// When the walk ends (docs/online.md, "Falls"): why, in a person's words, and the fall itself as
// it would look. The robot is taken as rigid from the moment it tips (its joints lock where they
// were) and turns about the edge of the support sole it tips over, under gravity alone,
//   I θ̈ = u . ((C(θ) - E) x M g),   C(θ) - E = Rot(u, θ) (C(0) - E),
// I the robot's moment of inertia about the edge line (point E, unit direction u), until another
// of its parts meets the ground; then it lies there. A simple pivot, not a contact simulation: it
// shows which way and how the robot falls, not how it bounces.
#include "model.hpp"
#include "world.hpp"

#include <string>
#include <vector>

namespace bopbop {

/// Why and how the walk ended.
struct Fall {
  enum class Cause { zmp_left_sole, foot_lifted, trunk_over, bad_landing, stumbled, non_finite };
  Cause cause = Cause::zmp_left_sole;
  Side foot = Side::right;  // the support foot (for bad_landing and stumbled: the foot that landed or struck)
  std::string edge;         // the support sole's edge it tips over: "toe", "heel", "outer edge", "inner edge"
  std::string direction;    // the way it falls, the robot's: "forwards", "backwards", "to its left", "to its right"
  double beyond = 0.0;      // m, how far past that edge the ZMP was (zmp_left_sole; 0 otherwise)
  double time = 0.0;        // s, simulated time
  std::string message;      // all of it in one sentence, for a person
};

/// "zmp_left_sole", "foot_lifted", ...: the cause as the API names it.
const char* cause_name(Fall::Cause cause);

/// The support sole's edge a fall goes over, in the world: the edge's two ends, and the outward
/// horizontal normal (unit).
struct SoleEdge {
  Vec3 from = Vec3::Zero(), to = Vec3::Zero(), outward = Vec3::UnitX();
  std::string name;       // "toe", "heel", "outer edge", "inner edge"
  std::string direction;  // "forwards", "backwards", "to its left", "to its right"
};

/// The edge of the support sole (corners in the world, as MotionCoordinator::sole_corners gives
/// them: front-left, front-right, back-right, back-left of the foot) that a point p of the sole's
/// frame (m; x forward, y left of the foot) is furthest past, relative to the sole's half sizes.
SoleEdge edge_towards(const SoleCorners& corners, Side foot, const Vec2& p, const Sole& sole);

/// A fall whose ZMP (support-foot frame, m) left the sole: edge, direction, how far past, message.
Fall zmp_fall(Side foot, const Vec2& zmp, const Sole& sole, const SoleCorners& corners, double time);
/// A fall of another cause: `what` says it ("the trunk fell over (waist pitch 1.6 rad)"); the
/// direction is that of `towards` (support-foot frame, m: the centre of mass over the sole).
Fall other_fall(Fall::Cause cause, Side foot, const std::string& what, const Vec2& towards, const Sole& sole,
                const SoleCorners& corners, double time);

/// The robot falling: rigid, turning about a sole edge under gravity until another part meets the
/// ground. `model` and `world` must outlive it.
class Topple {
 public:
  /// From every link's world pose when the walk ended (Model::links order), turning over `edge` of
  /// the support foot `support`'s sole. If the centre of mass is not yet past the edge (the ZMP
  /// left the sole by a dynamic moment, not by the weight), it starts with the rate that takes it
  /// over the edge.
  Topple(const Model& model, const World& world, const std::vector<Pose>& poses, const SoleEdge& edge, Side support);

  /// Advances dt (s) of simulated time (semi-implicit Euler on θ). False once it lies still.
  bool advance(double dt);
  bool lying() const { return lying_; }
  double angle() const { return angle_; }  // rad, turned about the edge so far

  /// Every link's world pose now (out resized once).
  void poses(std::vector<Pose>& out) const;
  Vec3 com() const;                             // m, world
  const Vec3& pivot() const { return point_; }  // m, world: the middle of the edge it turns on

 private:
  Pose turned() const;                                                   // the rigid motion Rot(u, θ) about the edge
  double height_above_ground(const Pose& turn, std::size_t link) const;  // m, of the link's lowest box corner
  double lowest_point(const Pose& turn) const;  // m above the ground, of the parts that may meet it

  const Model& model_;
  const World& world_;
  std::vector<Pose> start_;  // the links' world poses when it tipped
  Vec3 point_, axis_;        // E and u: a positive θ turns the robot outwards
  Vec3 com_start_;
  std::vector<bool> falls_;  // by link: may meet the ground
  double inertia_ = 0.0;     // kg m^2, about the edge
  double mass_ = 0.0;        // kg
  double angle_ = 0.0, rate_ = 0.0;
  bool lying_ = false;
};

}  // namespace bopbop
