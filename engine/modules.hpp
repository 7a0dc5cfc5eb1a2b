#pragma once
// The modules the Director's loop paces below the Drawer (paper section 3.2): the Motion
// Coordinator and BopBop World, each with its watch, a count of its cycles. "It triggers the
// Motion Coordinator until the watch of this module is greater than or equal to the Drawer's
// watch. Finally, the BopBop World's cycle is executed until its watch is greater than or equal
// to the Drawer's watch." A copy walks on exactly as the original would: the gait-change planner
// (gait_change.hpp) simulates ahead on one.
#include "motion_coordinator.hpp"
#include "world.hpp"

#include <functional>

namespace bopbop {

/// The sampling rates of the Director's three modules (Hz), and the ranges it accepts for them.
struct DirectorRates {
  double display = 60.0;   // Hz, frames (the Drawer)
  double motion = 1000.0;  // Hz, forward-dynamics steps (the Motion Coordinator)
  double world = 100.0;    // Hz, BopBop World's cycle
  static constexpr Range kDisplay{1.0, 1000.0}, kMotion = OnlineSettings::kRate, kWorld{1.0, 10000.0};  // Hz
};

class Modules {
 public:
  /// Walks `gait` on `world` (both must outlive the copies), simulating `simulated` if given
  /// (MotionCoordinator's). @throws what MotionCoordinator throws.
  Modules(const Model& model, const World& world, std::shared_ptr<const Solution> gait, const DirectorRates& rates,
          Control control, const Model* simulated = nullptr);

  /// Motion cycles until the Motion Coordinator's watch is at or past `drawer_watch`, the
  /// simulated time the Drawer shows in display periods (s × display rate). Watches compare as
  /// cycles_m / rate_m >= drawer_watch / rate_d, cross-multiplied: exact in doubles for integer
  /// rates and whole periods, so that each simulated second holds exactly `rate` cycles. Returns
  /// the cycles run. `before_cycle`, if given, is called before each cycle (the Director's
  /// control instants).
  long run_motion(double drawer_watch, const std::function<void()>& before_cycle = nullptr);
  /// BopBop World's cycles likewise: the ground under both soles; a swing foot deeper in the
  /// ground than kStumbleDepth has struck it, and the walk stops there. Returns the cycles run.
  long run_world(double drawer_watch);
  /// Both watches back to 0 (after a reset or a restart of the walk).
  void restart_watches();

  MotionCoordinator& motion() { return motion_; }
  const MotionCoordinator& motion() const { return motion_; }
  const World& world() const { return world_; }
  long motion_watch() const { return motion_watch_; }  // cycles since the start or the last reset
  long world_watch() const { return world_watch_; }

 private:
  void world_cycle();

  const World& world_;
  DirectorRates rates_;
  MotionCoordinator motion_;
  long motion_watch_ = 0, world_watch_ = 0;
};

}  // namespace bopbop
