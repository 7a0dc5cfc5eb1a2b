#pragma once
// GET /api/openapi.json: an OpenAPI 3 document made from the route table and the schemas of
// the bodies, with the ranges the engine checks.
#include <nlohmann/json_fwd.hpp>

#include <vector>

namespace bopbop::api {

struct Route;
nlohmann::json openapi_document(const std::vector<Route>& routes);

}  // namespace bopbop::api
