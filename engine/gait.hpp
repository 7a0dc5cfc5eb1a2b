#pragma once
// Gait parameters (api.md "Gait parameters"): step period, step length and the ZMP schedule,
// with the ranges the engine accepts. One shape everywhere: CLI, REST, presets.
#include "errors.hpp"
#include "model.hpp"

#include <string>
#include <vector>

namespace bopbop {

// Until phase `until`, the ZMP sits at (x, y) in the support-foot frame (m). y is positive
// towards the inside (the swing foot's side): mirrored to the support frame for the left foot.
struct ZmpSegment {
  double until = 1.0, x = 0.0, y = 0.0;
};
using ZmpSchedule = std::vector<ZmpSegment>;

struct GaitParameters {
  double step_period = 0.75;   // s (paper's reference gait)
  double step_length = 0.204;  // m
  ZmpSchedule zmp_schedule = {{0.20, -0.020, 0.0}, {0.75, 0.000, 0.0}, {1.00, 0.035, 0.0}};  // paper, section 4

  static constexpr Range kPeriod{0.5, 1.2};     // s: where a cold solve converges (tests sweep it)
  static constexpr Range kLength{0.05, 0.34};   // m
  static constexpr std::size_t kMaxSegments = 16;
};

// Throws ParameterError for the first bad field: period or length outside its range, or a schedule
// whose phases do not strictly increase to exactly 1 (also once multiplied by the period: the
// solver's breakpoints), or with a point outside the sole.
void validate(const GaitParameters& gait, const Sole& sole);
void validate_zmp_schedule(const ZmpSchedule& schedule, const Sole& sole);

// The schedule's segment index at time t of a step of period T: segment i covers
// [until_{i-1} T, until_i T), the breakpoints the solver integrates between (computed as they are,
// so that the two agree to the last bit, and not from the phase t / T, which may round across one).
int zmp_segment_at(const ZmpSchedule& schedule, double t, double step_period);

}  // namespace bopbop
