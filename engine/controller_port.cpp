#include "controller_port.hpp"

#include <cmath>
#include <sstream>

namespace bopbop {

void validate(const ControllerSettings& settings, double motion_rate) {
  check_range("rate", settings.rate, {ControllerSettings::kRate.min, motion_rate}, "Hz");
  const double per_instant = motion_rate / settings.rate;  // motion cycles per control instant
  if (std::abs(per_instant - std::round(per_instant)) > 1e-9 * per_instant) {
    std::ostringstream what;
    what << "the control rate must divide the motion rate (" << motion_rate << " Hz) a whole number of times, such as "
         << motion_rate << ", " << motion_rate / 2 << ", " << motion_rate / 4 << " or " << motion_rate / 5
         << " Hz; got " << settings.rate << " Hz";
    throw ParameterError("rate", what.str());
  }
  validate(settings.noise);
}

}  // namespace bopbop
