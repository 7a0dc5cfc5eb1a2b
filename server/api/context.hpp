#pragma once
// What every REST handler reaches (resources.hpp), owned by `bopbop serve`, and the one request a
// handler answers.
#include "api_limits.hpp"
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
  const Robot& robot;
  LiveSimulation& live;
  http::Broadcast& broadcast;  // the /ws stream: gait, sweep and error announcements
  SweepJobs& sweeps;
  OptimizationJobs& optimizations;
  PresetStore& presets;
  RecordingStore& recordings;
  const std::string& urdf;  // the robot's URDF text, in recordings and on Foxglove's /robot_description
  const ApiLimits& limits;
  Workers& workers;                          // solves and disk writes, off the I/O threads
  http::CachedBody& figures;                 // GET /api/figures: two sweeps, made once
  const http::ConnectionLimit& connections;  // for /api/stats
  const http::StreamCounters& foxglove;      // the Foxglove stream's, for /api/stats
  std::function<unsigned long()> requests;   // requests read since the start, for /api/stats
  std::string session_id;                    // new per server start
  std::string model_body;                    // GET /api/model, serialised once
  std::string openapi_body;                  // GET /api/openapi.json, made by the Router from its table
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  PreviewClients previews{};  // POST /api/solve?client=ID: each client's newest preview

  double uptime() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); }
};

/// One request being answered: the request, the {name} segments of its path, and the responder.
struct Call {
  const ApiRequest& request;
  std::vector<std::string> params;
  Responder respond;
};

}  // namespace bopbop::api
