#include "router.hpp"

#include "error_answers.hpp"
#include "openapi.hpp"
#include "resources.hpp"

#include <nlohmann/json.hpp>

#include <optional>

namespace bopbop::api {

namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 1;  // after the leading '/'
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    parts.push_back(path.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

// The {name} segments when `path` matches `pattern`, nothing otherwise.
std::optional<std::vector<std::string>> match(const std::vector<std::string>& pattern,
                                              const std::vector<std::string>& path) {
  if (pattern.size() != path.size()) return std::nullopt;
  std::vector<std::string> params;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i].front() == '{' && !path[i].empty())
      params.push_back(path[i]);
    else if (pattern[i] != path[i])
      return std::nullopt;
  }
  return params;
}

}  // namespace

Router::Router(ApiContext& context) : context_(context) {
  // clang-format off
  // One route per entry: method, path, handler, then the OpenAPI summary,
  // request and response schemas, success status and documented errors.
  routes_ = {
      {"GET", "/api/health", get_health,
       "Liveness, version and session id", "", "Health", 200, {}},
      {"GET", "/api/model", get_model,
       "The robot: links, visuals, joints, sole, pen, masses, and the body's revision", "", "Model", 200, {}},
      {"GET", "/api/body", get_body,
       "The body walked and solved on: its parameters (null for a URDF of one's own), mass, sole, revision", "",
       "Body", 200, {}},
      {"GET", "/api/body/urdf", get_body_urdf,
       "The body's URDF text", "", "", 200, {}},
      {"PUT", "/api/body", put_body,
       "Change the body: {parameters} of Winter's proportions or {urdf} of one's own, with an optional gait "
       "(partial over the live one); the walk starts again on it from the start; 409 while a recording runs, 422 "
       "for a body that cannot walk the gait",
       "BodyRequest", "Body", 200, {400, 409, 413, 415, 422, 429}},
      {"GET", "/api/gait", get_gait,
       "The live gait with its summary, and the one waiting for the next step boundary", "", "LiveGait", 200, {}},
      {"PUT", "/api/gait", put_gait,
       "Set the live gait (partial bodies keep the other fields): solved, planned through gaits solved on the way "
       "and walked ahead first, then taken at the next step boundary; 409 when it would fall (?from=reset starts "
       "it from a reset; so does a fallen robot)",
       "GaitParameters", "SolvedGait", 200, {400, 409, 413, 415, 422, 429}},
      {"POST", "/api/solve", post_solve,
       "Solve a gait (stateless); Accept: text/csv for CSV; ?rate=HZ (10 to 5000, default 250); "
       "?client=ID for a preview: warm from the walked gait, 409 superseded once a newer one of ID came",
       "GaitParameters", "Solution", 200, {400, 409, 413, 415, 422, 429}, false},
      {"POST", "/api/sweeps", post_sweep,
       "Start a sweep job over one gait parameter, or a grid: the product of ranges of several", "SweepRequest",
       "SweepStarted", 202, {400, 413, 415, 429}},
      {"GET", "/api/sweeps", list_sweeps,
       "The sweep jobs remembered, with their progress", "", "SweepList", 200, {}},
      {"GET", "/api/sweeps/{id}", get_sweep,
       "A sweep's progress, then its results (Accept: text/csv for CSV once finished)", "", "Sweep", 200, {404}},
      {"DELETE", "/api/sweeps/{id}", delete_sweep,
       "Cancel a sweep (it stops between points)", "", "Cancelled", 202, {404}},
      {"POST", "/api/optimizations", post_optimization,
       "Start a search for the gait that minimises a criterion of its power, within bounds", "OptimizationRequest",
       "OptimizationStarted", 202, {400, 413, 415, 429}},
      {"GET", "/api/optimizations", list_optimizations,
       "The searches remembered, with their progress", "", "OptimizationList", 200, {}},
      {"GET", "/api/optimizations/{id}", get_optimization,
       "A search's progress (solves, best value so far), then its result", "", "Optimization", 200, {404}},
      {"DELETE", "/api/optimizations/{id}", delete_optimization,
       "Stop a search (between polls; its result is the best gait found)", "", "Cancelled", 202, {404}},
      {"GET", "/api/sim", get_sim,
       "The live simulation: running or paused, speed, time, step, support foot", "", "Sim", 200, {}},
      {"PUT", "/api/sim", put_sim,
       "Pause, resume or change the speed factor (0.1 to 4); answered once applied", "SimChange", "Applied", 200,
       {400, 413, 415}},
      {"POST", "/api/sim/reset", post_reset,
       "Back to the start of the current gait; answered once applied", "", "Applied", 200, {400, 415}},
      {"POST", "/api/sim/push", post_push,
       "Push the trunk: force (N, world frame) for a duration (s); answered once it acts", "Push", "Applied", 200,
       {400, 413, 415}},
      {"GET", "/api/stats", get_stats,
       "The Producer's figures, and the server's: clients, frames sent and dropped", "", "Stats", 200, {}},
      {"GET", "/api/presets", list_presets,
       "Saved gait parameters", "", "PresetList", 200, {}},
      {"GET", "/api/presets/{name}", get_preset,
       "One preset", "", "Preset", 200, {400, 404}},
      {"PUT", "/api/presets/{name}", put_preset,
       "Save gait parameters under a name (1 to 64 of A-Z a-z 0-9 _ -); 201 when new",
       "GaitParameters", "Preset", 200, {400, 413, 415, 429}},
      {"DELETE", "/api/presets/{name}", delete_preset,
       "Delete a preset", "", "", 204, {400, 404}},
      {"GET", "/api/recorder", get_recorder,
       "The recorder: its ring of the last frames, and the recording running if one is", "", "Recorder", 200, {}},
      {"POST", "/api/recorder/start", post_recorder_start,
       "Start recording the live walk under a name (1 to 64 of A-Z a-z 0-9 _ -)", "RecorderStart", "Recorder", 200,
       {400, 409, 413, 415, 429}},
      {"POST", "/api/recorder/stop", post_recorder_stop,
       "Stop the recording and keep it (MCAP and CSV, at most the ring's seconds)", "", "Recording", 201,
       {409, 429}},
      {"GET", "/api/recordings", list_recordings,
       "The recordings kept, with their sizes and the caps", "", "RecordingList", 200, {}},
      {"POST", "/api/recordings", post_recording,
       "Keep the last N seconds of the ring as a recording under a name", "RecordingLast", "Recording", 201,
       {400, 409, 413, 415, 429}},
      {"GET", "/api/recordings/{name}", get_recording,
       "Download a recording: MCAP (application/x-mcap), or ?format=csv for its CSV", "", "", 200, {400, 404}},
      {"DELETE", "/api/recordings/{name}", delete_recording,
       "Delete a recording", "", "", 204, {400, 404}},
      {"GET", "/api/figures", get_figures,
       "The paper's Figures 4 to 7 ready to draw: figures.json of bopbop figures; made once, then 304 on "
       "If-None-Match with its ETag", "", "Figures", 200, {}},
      {"GET", "/api/openapi.json", get_openapi,
       "This document", "", "OpenApi", 200, {}},
  };
  // clang-format on
  for (Route& route : routes_) route.pattern = split_path(route.path);
  context_.openapi_body = openapi_document(routes_).dump();
}

void Router::handle(const ApiRequest& request, const Responder& respond) const {
  const std::vector<std::string> path = split_path(request.path);
  const std::string method = request.method == "HEAD" ? "GET" : request.method;  // HEAD: the GET without its body
  std::string allowed;
  for (const Route& route : routes_) {
    const auto params = match(route.pattern, path);
    if (!params) continue;
    if (route.method != method) {
      allowed += (allowed.empty() ? "" : ", ") + route.method;
      continue;
    }
    Call call{request, *params, respond};
    try {
      route.handler(context_, call);
    } catch (...) {
      respond(answer_for(std::current_exception(), request.line()));
    }
    return;
  }
  if (allowed.empty()) return respond(http::error_response(ApiError(404, "not_found", "no endpoint " + request.path)));
  ApiResponse response = http::error_response(
      ApiError(405, "method_not_allowed",
               request.method + " is not allowed on " + request.path + " (allowed: " + allowed + ")"));
  response.headers.emplace_back("Allow", allowed);
  respond(std::move(response));
}

}  // namespace bopbop::api
