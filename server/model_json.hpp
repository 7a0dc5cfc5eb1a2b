#pragma once
// GET /api/model: what the viewer draws and labels, in the URDF's own frames (SI units).
#include "model.hpp"

#include <nlohmann/json_fwd.hpp>

namespace bopbop::server {

nlohmann::json model_to_json(const Model& model);

}  // namespace bopbop::server
