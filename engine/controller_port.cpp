#include "controller_port.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bopbop {

VecA controller_torques_from_json(const nlohmann::json& torque) {
  if (!torque.is_object()) throw ParameterError("torque", "torque must be an object of joint names to N m");
  VecA added = VecA::Zero();
  for (const auto& [name, value] : torque.items()) {
    const std::string field = "torque." + name;
    const auto joint = std::find(kActuatedNames.begin(), kActuatedNames.end(), name);
    if (joint == kActuatedNames.end()) {
      std::string joints;
      for (const char* j : kActuatedNames) joints += (joints.empty() ? "" : ", ") + std::string(j);
      throw ParameterError(field, "no joint " + name + " (the joints: " + joints + ")");
    }
    if (!value.is_number() || !std::isfinite(value.get<double>()) ||
        std::abs(value.get<double>()) > kMaxControllerTorque) {
      std::ostringstream what;
      what << field << " must be a number from -" << kMaxControllerTorque << " to " << kMaxControllerTorque
           << " N m, got " << value.dump();
      throw ParameterError(field, what.str());
    }
    added[joint - kActuatedNames.begin()] = value.get<double>();
  }
  return added;
}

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
