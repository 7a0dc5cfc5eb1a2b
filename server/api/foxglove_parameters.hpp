#pragma once
// The parameters Foxglove's Parameters panel shows and sets (docs/foxglove.md): the live gait,
// /gait/step_period (s), /gait/step_length (m), /gait/zmp_schedule ([{until, x, y}], m), and the
// simulation, /sim/speed (factor) and /sim/paused. Setting them is PUT /api/gait and PUT /api/sim
// by other means: the same bodies, checked by the same functions (resources.hpp).
#include "engine/director.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace bopbop::api {

/// {"name", "value", "type"} of each parameter named in `names` (every one when empty; unknown
/// names are left out), the gait's from `gait` (the latest accepted), the rest from `status`, but
/// those of `accepted` ({name: value}, just set: the Director takes them at its next tick) from it.
nlohmann::json parameter_values(const GaitParameters& gait, const SimStatus& status,
                                const std::vector<std::string>& names,
                                const nlohmann::json& accepted = nlohmann::json::object());

/// A setParameters' list split into the bodies of PUT /api/gait and PUT /api/sim (empty objects
/// when it sets none of theirs).
struct ParameterBodies {
  nlohmann::json gait = nlohmann::json::object(), sim = nlohmann::json::object();
  /// {parameter name: value} of both.
  nlohmann::json values() const;
};
/// @throws ApiError 400 invalid_parameter naming a parameter that is unknown, unset or not an
///   object with a name.
ParameterBodies parameter_bodies(const nlohmann::json& parameters);

/// The parameter a field of those bodies is ("step_period" is "/gait/step_period"); `field` as
/// it is when it is none of theirs.
std::string parameter_of_field(const std::string& field);

}  // namespace bopbop::api
