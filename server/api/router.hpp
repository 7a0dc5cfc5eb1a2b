#pragma once
// The REST API of docs/api.md as one table: each route names its method, path, handler
// (resources.hpp) and what the OpenAPI document says of it, so that the document is made from the
// table and cannot drift. The Router takes the requests the Site hands it (/api/...), matches the
// table and calls the handler; whatever a handler throws becomes its error answer.
#include "context.hpp"

#include <string>
#include <vector>

namespace bopbop::api {

using Handler = void (*)(ApiContext&, Call&);

struct Route {
  std::string method, path;  // "GET", "/api/presets/{name}"
  Handler handler;
  /// For the OpenAPI document:
  std::string summary;
  std::string request_schema;   // name of the JSON body's schema; empty: no body
  std::string response_schema;  // name of the success body's schema; empty: none
  int success = 200;
  std::vector<int> errors;                // the documented error statuses
  bool body_required = true;              // when there is a body schema
  std::vector<std::string> pattern = {};  // the path's segments, split once
};

class Router {
 public:
  /// Builds the table and writes the OpenAPI document into context.openapi_body.
  explicit Router(ApiContext& context);

  /// Answers through `respond` exactly once, now or later from a worker; never throws.
  void handle(const ApiRequest& request, const Responder& respond) const;
  const std::vector<Route>& routes() const { return routes_; }

 private:
  ApiContext& context_;
  std::vector<Route> routes_;
};

}  // namespace bopbop::api
