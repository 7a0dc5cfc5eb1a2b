#include "modules.hpp"

#include <iomanip>
#include <sstream>

namespace bopbop {

namespace {

OnlineSettings motion_settings(const DirectorRates& rates, Control control) {
  check_range("display", rates.display, DirectorRates::kDisplay, "Hz");
  check_range("motion", rates.motion, DirectorRates::kMotion, "Hz");
  check_range("world", rates.world, DirectorRates::kWorld, "Hz");
  OnlineSettings s;
  s.rate = rates.motion;
  s.control = control;
  return s;
}

}  // namespace

Modules::Modules(const Model& model, const World& world, std::shared_ptr<const Solution> gait,
                 const DirectorRates& rates, Control control, const Model* simulated)
    : world_(world),
      rates_(rates),
      motion_(model, world, std::move(gait), motion_settings(rates, control), simulated) {}

long Modules::run_motion(double drawer_watch, const std::function<void()>& before_cycle) {
  long cycles = 0;
  for (; static_cast<double>(motion_watch_) * rates_.display < drawer_watch * rates_.motion;
       ++motion_watch_, ++cycles) {
    if (before_cycle) before_cycle();
    motion_.cycle();
  }
  return cycles;
}

long Modules::run_world(double drawer_watch) {
  long cycles = 0;
  for (; static_cast<double>(world_watch_) * rates_.display < drawer_watch * rates_.world; ++world_watch_, ++cycles)
    world_cycle();
  return cycles;
}

void Modules::restart_watches() { motion_watch_ = world_watch_ = 0; }

void Modules::world_cycle() {
  if (motion_.fallen()) return;
  const Side support = motion_.support();
  const GroundContact contact =
      ground_contact(world_, motion_.sole_corners(support), motion_.sole_corners(other(support)));
  if (contact.swing_clearance >= -kStumbleDepth) return;
  std::ostringstream what;
  what << std::fixed << std::setprecision(1) << "its " << side_name(other(support)) << " foot struck the "
       << world_.name() << ", " << -contact.swing_clearance * 1000.0 << " mm deep";
  motion_.stop(Fall::Cause::stumbled, what.str());
}

}  // namespace bopbop
