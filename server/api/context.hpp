#pragma once
// What every REST handler reaches (resources.hpp), owned by `bopbop serve`, and the one request a
// handler answers.
#include "api_limits.hpp"
#include "current_body.hpp"
#include "live_simulation.hpp"
#include "optimization_jobs.hpp"
#include "preset_store.hpp"
#include "preview_clients.hpp"
#include "recording_store.hpp"
#include "sweep_jobs.hpp"
#include "workers.hpp"

#include "http/broadcast.hpp"
#include "http/cached_body.hpp"
#include "http/connection_limit.hpp"
#include "http/message.hpp"

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace bopbop::api {

using http::ApiError;
using http::ApiRequest;
using http::ApiResponse;
using http::Responder;

struct ApiContext {
  CurrentBody& body;  // the body walked and solved on: robot() takes it for one job
  LiveSimulation& live;
  http::Broadcast& broadcast;  // the /ws stream: gait, sweep and error announcements
  SweepJobs& sweeps;
  OptimizationJobs& optimizations;
  PresetStore& presets;
  RecordingStore& recordings;
  const ApiLimits& limits;
  Workers& workers;                          // solves and disk writes, off the I/O threads
  http::CachedBody& figures;                 // GET /api/figures: two sweeps, made once
  const http::ConnectionLimit& connections;  // for /api/stats
  const http::StreamCounters& foxglove;      // the Foxglove stream's, for /api/stats
  std::function<unsigned long()> requests;   // requests read since the start, for /api/stats
  std::string session_id;                    // new per server start
  std::string models;                        // the models folder: PUT /api/body's Winter table and human gait
  /// PUT /api/body's last stage: `body` (made and checked) walks `gait` (solved on it) from the
  /// start, and whatever follows the body (the streams, the controller) is told.
  /// @throws what LiveSimulation::change_body() throws; nothing has changed then.
  std::function<void(ServedBody body, std::shared_ptr<const Solution> gait)> change_body;
  std::string openapi_body;  // GET /api/openapi.json, made by the Router from its table
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  PreviewClients previews{};  // POST /api/solve?client=ID: each client's newest preview

  /// The body now, for one job: it lives as long as the job holds it.
  std::shared_ptr<const Robot> robot() const { return body.get()->robot; }

  double uptime() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); }
};

/// One request being answered: the request, the {name} segments of its path, and the responder.
struct Call {
  const ApiRequest& request;
  std::vector<std::string> params;
  Responder respond;
};

}  // namespace bopbop::api
