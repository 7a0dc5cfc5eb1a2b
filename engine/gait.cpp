#include "gait.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace bopbop {

namespace {

// The solver integrates between the breakpoints until_i T: a segment a few ulps long may vanish
// once multiplied by T (or the first end at 0), which the integrator refuses.
void check_breakpoints(const GaitParameters& gait) {
  const ZmpSchedule& schedule = gait.zmp_schedule;
  double previous = 0.0;
  for (std::size_t i = 0; i + 1 < schedule.size(); ++i) {
    const double breakpoint = schedule[i].until * gait.step_period;
    if (!(breakpoint > previous && breakpoint < gait.step_period)) {
      const std::string name = "zmp_schedule[" + std::to_string(i) + "].until";
      std::ostringstream out;
      out << std::setprecision(17) << name << " " << schedule[i].until << " leaves segment " << i << " or " << i + 1
          << " no time of its own at step_period " << gait.step_period << " s";
      throw ParameterError(name, out.str());
    }
    previous = breakpoint;
  }
}

}  // namespace

void validate_zmp_schedule(const ZmpSchedule& schedule, const Sole& sole) {
  if (schedule.empty() || schedule.size() > GaitParameters::kMaxSegments) {
    std::ostringstream out;
    out << "zmp_schedule must have 1 to " << GaitParameters::kMaxSegments << " segments, got " << schedule.size();
    throw ParameterError("zmp_schedule", out.str());
  }
  double previous = 0.0;
  for (std::size_t i = 0; i < schedule.size(); ++i) {
    const ZmpSegment& seg = schedule[i];
    const std::string name = "zmp_schedule[" + std::to_string(i) + "]";
    std::ostringstream out;
    if (!(std::isfinite(seg.until) && seg.until > previous && seg.until <= 1.0)) {
      out << name << ".until must increase strictly within (" << previous << ", 1], got " << seg.until;
      throw ParameterError(name + ".until", out.str());
    }
    const double hx = 0.5 * sole.length, hy = 0.5 * sole.width;
    if (!(std::isfinite(seg.x) && std::abs(seg.x) <= hx)) {
      out << name << ".x must be between " << -hx << " and " << hx << " m (inside the sole), got " << seg.x;
      throw ParameterError(name + ".x", out.str());
    }
    if (!(std::isfinite(seg.y) && std::abs(seg.y) <= hy)) {
      out << name << ".y must be between " << -hy << " and " << hy << " m (inside the sole), got " << seg.y;
      throw ParameterError(name + ".y", out.str());
    }
    previous = seg.until;
  }
  if (schedule.back().until != 1.0) {
    std::ostringstream out;
    out << "zmp_schedule[" << schedule.size() - 1 << "].until must be 1 (the last segment ends the step), got "
        << schedule.back().until;
    throw ParameterError("zmp_schedule[" + std::to_string(schedule.size() - 1) + "].until", out.str());
  }
}

void validate(const GaitParameters& gait, const Sole& sole) {
  check_range("step_period", gait.step_period, GaitParameters::kPeriod, "s");
  check_range("step_length", gait.step_length, GaitParameters::kLength, "m");
  validate_zmp_schedule(gait.zmp_schedule, sole);
  check_breakpoints(gait);
}

int zmp_segment_at(const ZmpSchedule& schedule, double t, double step_period) {
  const int last = static_cast<int>(schedule.size()) - 1;
  for (int i = 0; i < last; ++i)
    if (t < schedule[i].until * step_period) return i;
  return last;
}

}  // namespace bopbop
