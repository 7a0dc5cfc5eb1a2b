#pragma once
// BopBop World (paper section 3): the virtual world BopBop lives in. The paper's was "not
// currently implemented: BopBop still lives in an ideal world, moving along flat surfaces"; here it
// is an interface with flat ground behind it, so that a slope or stairs can take its place later
// without the Motion Coordinator or the Director changing. World frame: x forward, y left, z up.
#include "model.hpp"

#include <array>
#include <string>

namespace bopbop {

/// BopBop World's ground, as the Director and the Motion Coordinator see it.
class World {
 public:
  virtual ~World() = default;
  /// Height of the ground surface (m, world z) under the point (x, y) (m, world frame).
  virtual double ground_height(double x, double y) const = 0;
  /// What the ground is, for messages ("flat ground").
  virtual std::string name() const = 0;
};

/// The paper's ideal world: a horizontal plane.
class FlatGround final : public World {
 public:
  /// The plane at world z = height (m).
  explicit FlatGround(double height = 0.0) : height_(height) {}
  double ground_height(double, double) const override { return height_; }
  std::string name() const override { return "flat ground"; }

 private:
  double height_;
};

/// The four bottom corners of a sole, world frame (m).
using SoleCorners = std::array<Vec3, 4>;

/// What BopBop World's cycle measures of the feet against its ground.
struct GroundContact {
  double support_height = 0.0;   // m, mean height of the support sole's corners above the ground
  double swing_clearance = 0.0;  // m, lowest swing-sole corner above the ground (< 0: in the ground)
};

/// Heights of the corners above world.ground_height under each of them (m). Throws nothing of
/// its own.
GroundContact ground_contact(const World& world, const SoleCorners& support, const SoleCorners& swing);

/// The swing sole may dip this far (m) into the ground (the feet leave and land flat, so a
/// clearance of 0 at lift-off and touch-down is nominal); deeper, the foot has struck the ground.
constexpr double kStumbleDepth = 0.005;

}  // namespace bopbop
