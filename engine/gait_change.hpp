#pragma once
// A change of the walked gait, planned and tried before it is made (docs/online.md, "Gait
// changes"). Rather than jump from one periodic gait to another at one step boundary, the walk
// goes through intermediate periodic gaits solved by continuation, one a step: the step period,
// the step length and the ZMP schedule's points move in equal parts from the old gait to the new
// one, no part larger than GaitChangeSettings allows, each gait solved warm from the one before.
// Each boundary is then a small change, which the Motion Coordinator's blend and the balance
// controller take in their stride. The plan is then walked ahead on a copy of the walk (the
// modules under their watches, exactly as the Director would go on) to the new gait and some
// steps of it: a change that would make the robot fall is refused before anything changes.
#include "director.hpp"

#include <memory>
#include <string>
#include <vector>

namespace bopbop {

/// How large each step of a gait change may be, and how far ahead it is tried.
struct GaitChangeSettings {
  double period_step = 0.05;  // s: the most the step period changes from one step to the next
  double length_step = 0.02;  // m: likewise the step length
  double zmp_step = 0.01;     // m: likewise any point of the ZMP schedule (phases: a tenth of a step)
  int steps_after = 4;        // steps of the new gait walked ahead before the change is accepted
};

/// A planned gait change.
struct GaitChange {
  std::vector<std::shared_ptr<const Solution>> plan;  // one gait a step, the new gait last
  bool walkable = false;  // walked ahead to the new gait and steps_after steps of it without a fall
  std::string reason;     // why not, in words ("" when walkable)
  double ahead = 0.0;     // s of simulated time walked ahead
};

/// The gaits between `from` and `to` (exclusive of `from`, inclusive of `to`): as few equal parts
/// as keep each change within `settings`. Schedules with the same number of segments are moved
/// point by point (phases and positions, which stay increasing and on the sole); otherwise the
/// intermediates keep the old schedule for the first half and take the new one for the second.
std::vector<GaitParameters> continuation(const GaitParameters& from, const GaitParameters& to,
                                         const GaitChangeSettings& settings);

/// The plan from the gait `now` walks to `target` (solved), and the verdict of walking it ahead
/// from `now` (a copy: the live walk is not touched). Intermediates are solved warm, the first from
/// the gait being walked, at the target's sample rate; one with no periodic solution makes the
/// change not walkable (reason).
/// @throws ParameterError for a bad `target` (not one the Motion Coordinator can walk).
GaitChange plan_gait_change(const Robot& robot, const Snapshot& now, std::shared_ptr<const Solution> target,
                            const GaitChangeSettings& settings = {});

}  // namespace bopbop
