#pragma once
// The robot as GET /api/model gives it: what the viewer draws and labels, in the URDF's own frames
// (SI units).
#include "engine/model.hpp"

#include <nlohmann/json_fwd.hpp>

namespace bopbop::api {

nlohmann::json model_to_json(const Model& model);

}  // namespace bopbop::api
