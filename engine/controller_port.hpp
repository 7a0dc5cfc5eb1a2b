#pragma once
// An external controller as the Director sees it (docs/online.md, "External controllers"): at each
// of its control instants the Director reads the sensors (sensors.hpp) and exchanges the readings
// for an answer through a ControllerPort; the answer's torques are added to the solved ones (or
// replace the built-in feedback) until the next instant. How the readings travel (a WebSocket, a
// function call in a test) is the port's business: nothing here knows a network or a clock.
#include "sensors.hpp"

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace bopbop {

/// How simulated time waits for the controller.
enum class ControllerTiming {
  lock_step,  // each instant waits for its answer: repeatable, for controllers slower than real time
  real_time,  // an answer is due within one control period of wall time; a late one is a miss
};
/// What a missed deadline does (ControllerTiming::real_time).
enum class OnMiss {
  hold,      // the last answer stays applied
  built_in,  // the built-in control alone until the next answer in time
};

/// Torques an external controller may add, per joint (N m): more is refused, and the walk falls
/// back to the built-in control.
constexpr double kMaxControllerTorque = 500.0;  // N m

/// A controller's torques from {joint name: N m}, joints left out 0 (actuated order).
/// @throws ParameterError naming "torque" (not an object) or "torque.<name>": no such joint, or not
///   a number within ±kMaxControllerTorque.
VecA controller_torques_from_json(const nlohmann::json& torque);

/// What a controller asks for when it takes charge.
struct ControllerSettings {
  double rate = 200.0;  // Hz, control instants per simulated second: the motion rate over a whole number
  ControllerTiming timing = ControllerTiming::lock_step;
  OnMiss on_miss = OnMiss::hold;
  bool feedback = true;  // false: the built-in feedback off, P = P_ff + the controller's torques
  SensorNoise noise;
  static constexpr Range kRate{50.0, 20000.0};  // Hz, and at most the motion rate
};

/// @throws ParameterError naming "rate" when it is outside 50 Hz to `motion_rate` or does not
/// divide it a whole number of times, or a "noise.*" field out of its range.
void validate(const ControllerSettings& settings, double motion_rate);

/// The answer to one exchange.
struct ControllerAnswer {
  enum Kind {
    torques,   // `command` from now until the next instant
    missed,    // no answer in time (real time): counted, then OnMiss
    released,  // the controller is gone or refused (`reason`): the built-in control takes over
  } kind = released;
  ExternalTorque command;
  std::string reason;
};

/// The Director's side of one external controller.
class ControllerPort {
 public:
  virtual ~ControllerPort() = default;
  /// The answer to `readings`. Lock-step: when it comes; real time: within `budget` (s of wall time,
  /// one control period over the speed factor) or a miss. The Director's loop waits in here.
  virtual ControllerAnswer exchange(const SensorReadings& readings, double budget) = 0;
  /// The walk has stopped (`reason`, Fall::message): no readings come until a reset or a restart.
  virtual void fell(const std::string& reason) = 0;
};

}  // namespace bopbop
