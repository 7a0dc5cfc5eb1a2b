#include "world.hpp"

#include <algorithm>

namespace bopbop {

GroundContact ground_contact(const World& world, const SoleCorners& support, const SoleCorners& swing) {
  const auto height = [&](const Vec3& p) { return p.z() - world.ground_height(p.x(), p.y()); };
  GroundContact c;
  c.swing_clearance = height(swing[0]);
  for (int i = 0; i < 4; ++i) {
    c.support_height += 0.25 * height(support[i]);
    c.swing_clearance = std::min(c.swing_clearance, height(swing[i]));
  }
  return c;
}

}  // namespace bopbop
