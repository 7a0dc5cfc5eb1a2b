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

// One coordinate of a ZMP point: finite, and within +-half (m) of the sole's centre when there is a sole.
void check_point(const std::string& field, double value, const double* half) {
  if (std::isfinite(value) && (!half || std::abs(value) <= *half)) return;
  std::ostringstream out;
  if (half)
    out << field << " must be between " << -*half << " and " << *half << " m (inside the sole), got " << value;
  else
    out << field << " must be a finite number (m), got " << value;
  throw ParameterError(field, out.str());
}

// validate_zmp_schedule(schedule, *sole); with no sole, the points need only be finite.
void check_schedule(const ZmpSchedule& schedule, const Sole* sole) {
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
    const double hx = sole ? 0.5 * sole->length : 0.0, hy = sole ? 0.5 * sole->width : 0.0;
    check_point(name + ".x", seg.x, sole ? &hx : nullptr);
    check_point(name + ".y", seg.y, sole ? &hy : nullptr);
    previous = seg.until;
  }
  if (schedule.back().until != 1.0) {
    std::ostringstream out;
    out << "zmp_schedule[" << schedule.size() - 1 << "].until must be 1 (the last segment ends the step), got "
        << schedule.back().until;
    throw ParameterError("zmp_schedule[" + std::to_string(schedule.size() - 1) + "].until", out.str());
  }
}

// validate(gait, *sole), or validate(gait) when `sole` is null.
void check_gait(const GaitParameters& gait, const Sole* sole) {
  check_range("step_period", gait.step_period, GaitParameters::kPeriod, "s");
  check_range("step_length", gait.step_length, GaitParameters::kLength, "m");
  check_schedule(gait.zmp_schedule, sole);
  check_breakpoints(gait);
}

}  // namespace

void validate_zmp_schedule(const ZmpSchedule& schedule, const Sole& sole) { check_schedule(schedule, &sole); }

void validate(const GaitParameters& gait, const Sole& sole) { check_gait(gait, &sole); }

void validate(const GaitParameters& gait) { check_gait(gait, nullptr); }

int zmp_segment_at(const ZmpSchedule& schedule, double t, double step_period) {
  const int last = static_cast<int>(schedule.size()) - 1;
  for (int i = 0; i < last; ++i)
    if (t < schedule[i].until * step_period) return i;
  return last;
}

}  // namespace bopbop
