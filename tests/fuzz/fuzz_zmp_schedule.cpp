// The ZMP schedule: validate() on a step period and any schedule, then, for an accepted one, the
// ZMP reference the semi-inverse step follows (TrunkSystem). Its breakpoints lie strictly inside
// (0, T) in increasing order (the integrator refuses others), and at the start, middle and end of
// every segment the reference is that segment's point, as zmp_segment_at says.
//
// The input is text: whitespace-separated numbers as strtod reads them (decimals, hex floats,
// inf, nan), the step period (s) first, then until, x, y (m) for each segment.
#include "engine/semi_inverse.hpp"
#include "fuzz_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace bopbop::fuzz {
namespace {

std::vector<double> numbers(const std::string& text) {
  std::vector<double> out;
  const char* at = text.c_str();  // strtod stops at the NUL that c_str() adds
  for (char* end = nullptr;; at = end) {
    const double v = std::strtod(at, &end);
    if (end == at) return out;
    out.push_back(v);
  }
}

GaitParameters gait_of(const std::vector<double>& v) {
  GaitParameters gait;
  gait.step_period = v.empty() ? gait.step_period : v[0];
  gait.zmp_schedule.clear();
  for (std::size_t i = 1; i + 2 < v.size(); i += 3) gait.zmp_schedule.push_back({v[i], v[i + 1], v[i + 2]});
  return gait;
}

// Segment i's reference at t: TrunkSystem's, and the schedule's own (zmp_segment_at).
void check_point(const TrunkSystem& system, const GaitParameters& gait, Side support, int i, double t) {
  const ZmpSchedule& schedule = gait.zmp_schedule;
  require(zmp_segment_at(schedule, t, gait.step_period) == i, "zmp_segment_at(t, T) is the segment holding t");
  require(system.zmp_at(t) == zmp_point(schedule[static_cast<std::size_t>(i)], support),
          "TrunkSystem::zmp_at(t) is the point of the segment holding t");
}

void check_reference(const GaitParameters& gait) {
  const Robot& r = robot();
  const LegMotion legs(r.model.leg, r.human, gait.step_length, gait.step_period);
  const SupportTree& tree = r.model.support_tree(Side::right);
  const TrunkSystem system(tree, legs, gait.zmp_schedule);
  const int n = static_cast<int>(gait.zmp_schedule.size());
  const double T = gait.step_period;
  require(system.breakpoint_count() == n - 1, "one breakpoint between each two segments");
  const double* b = system.breakpoints();
  for (int i = 0; i < n; ++i) {
    const double start = i == 0 ? 0.0 : b[i - 1], end = i == n - 1 ? T : b[i];
    require(start < end, "breakpoints increase strictly inside (0, T)");
    const double last = i == n - 1 ? T : std::nextafter(end, 0.0);  // the last segment holds T itself
    check_point(system, gait, tree.support, i, start);
    // The middle, but for a segment 1 ulp long, whose middle rounds up onto the next one.
    check_point(system, gait, tree.support, i, std::min(start + 0.5 * (end - start), last));
    check_point(system, gait, tree.support, i, last);
  }
}

}  // namespace
}  // namespace bopbop::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bopbop;
  const GaitParameters gait = fuzz::gait_of(fuzz::numbers(std::string(reinterpret_cast<const char*>(data), size)));
  try {
    validate(gait, fuzz::robot().model.sole);
  } catch (const ParameterError&) {
    return 0;  // refused: the JSON target checks the refusal's answer
  }
  fuzz::check_reference(gait);
  return 0;
}
