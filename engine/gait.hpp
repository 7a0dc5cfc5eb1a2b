#pragma once
// Gait parameters (api.md "Gait parameters"): step period, step length and the ZMP schedule,
// with the ranges the engine accepts. One shape everywhere: CLI, REST, presets.
#include "errors.hpp"
#include "model.hpp"

#include <string>
#include <vector>

namespace bopbop {

/// Until phase `until`, the ZMP sits at (x, y) in the support-foot frame (m). y is positive
/// towards the inside (the swing foot's side): mirrored to the support frame for the left foot.
struct ZmpSegment {
  double until = 1.0, x = 0.0, y = 0.0;  // phase t / T (no unit); m; m
};
/// The ZMP's path over one step: segments in phase order, the last one until 1.
using ZmpSchedule = std::vector<ZmpSegment>;

/// One gait: what a solve takes (api.md "Gait parameters"), with the ranges validate() accepts.
struct GaitParameters {
  double step_period = 0.75;   // s (paper's reference gait)
  double step_length = 0.204;  // m
  ZmpSchedule zmp_schedule = {{0.20, -0.020, 0.0}, {0.75, 0.000, 0.0}, {1.00, 0.035, 0.0}};  // paper, section 4

  static constexpr Range kPeriod{0.5, 1.2};        // s: where a cold solve converges (tests sweep it)
  static constexpr Range kLength{0.05, 0.34};      // m
  static constexpr std::size_t kMaxSegments = 16;  // segments in zmp_schedule, at most
};

/// Checks a gait against the engine's ranges and the sole (the leg motion's own limits are
/// LegMotion's to check).
/// @throws ParameterError for the first bad field: "step_period" outside kPeriod (s),
///   "step_length" outside kLength (m), or the schedule's as validate_zmp_schedule() names them,
///   and "zmp_schedule[i].until" when a breakpoint until_i T leaves a segment no time of its own.
void validate(const GaitParameters& gait, const Sole& sole);
/// What validate(gait, sole) checks that does not depend on the body: the ranges, the segment
/// count, the phases and the breakpoints, and every point finite. Whether the points are inside
/// the sole is left to validate(gait, sole) (solve_gait() calls it with the body's sole).
/// @throws ParameterError as validate(gait, sole) does, but never for a finite point outside a sole.
void validate(const GaitParameters& gait);
/// Checks a ZMP schedule alone: 1 to kMaxSegments segments, phases strictly increasing to
/// exactly 1, every point inside the sole (|x| <= length / 2, |y| <= width / 2, m).
/// @throws ParameterError naming "zmp_schedule" (segment count) or the bad
///   "zmp_schedule[i].until", ".x" or ".y".
void validate_zmp_schedule(const ZmpSchedule& schedule, const Sole& sole);

/// The schedule's segment index at time t (s) of a step of period T (s): segment i covers
/// [until_{i-1} T, until_i T), the breakpoints the solver integrates between (computed as they are,
/// so that the two agree to the last bit, and not from the phase t / T, which may round across one).
/// The last segment also takes t >= T. `schedule` must not be empty; throws nothing.
int zmp_segment_at(const ZmpSchedule& schedule, double t, double step_period);

}  // namespace bopbop
