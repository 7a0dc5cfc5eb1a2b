#pragma once
// The REST API of api.md as a table: each route names its method, path, handler and what the
// OpenAPI document says of it, so that the document is made from the table and cannot drift.
// Handlers validate, then post to the Director or hand a solve to a worker; none runs the
// simulation itself.
#include "access_control.hpp"
#include "api_message.hpp"
#include "connection_limit.hpp"
#include "limits.hpp"
#include "live_simulation.hpp"
#include "presets.hpp"
#include "static_files.hpp"
#include "sweep_jobs.hpp"

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace bopbop::server {

// Everything the handlers reach, owned by `bopbop serve`.
struct ServerContext {
  const Robot& robot;
  LiveSimulation& live;
  Broadcast& broadcast;
  SweepJobs& sweeps;
  PresetStore& presets;
  const StaticFiles& web;
  const Limits& limits;
  const AccessPolicy& access;
  const ConnectionLimit& connections;
  std::function<void(std::function<void()>)> off_loop;  // runs a job on a worker thread (solves)
  std::string session_id;                               // new per server start
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
};

// One request being answered: the request, the {name} segments of its path, and the responder.
struct Call {
  const ApiRequest& request;
  std::vector<std::string> params;
  Responder respond;
};

struct Route {
  std::string method, path;  // "GET", "/api/presets/{name}"
  std::function<void(Call&)> handler;
  // For the OpenAPI document:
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
  explicit Router(ServerContext& context);
  ~Router();
  // Answers through `respond` exactly once, now or later from a worker; never throws.
  void handle(const ApiRequest& request, Responder respond) const;
  const std::vector<Route>& routes() const { return routes_; }

 private:
  class Handlers;
  void dispatch_api(const ApiRequest& request, Responder respond) const;

  ServerContext& context_;
  std::unique_ptr<Handlers> handlers_;
  std::vector<Route> routes_;
};

}  // namespace bopbop::server
