#pragma once
// The REST handlers, one file per resource (docs/api.md, "REST endpoints"). Each validates
// everything before it changes anything, then answers now, or posts to the Director, or hands a
// solve to the workers; none runs the simulation itself. The Router's table (router.cpp) says
// which method and path reach which.
#include "context.hpp"

#include <nlohmann/json_fwd.hpp>

#include <memory>
#include <string>
#include <vector>

namespace bopbop::api {

/// health and stats (stats_resource.cpp)
void get_health(ApiContext& context, Call& call);
void get_stats(ApiContext& context, Call& call);

/// the robot (model_resource.cpp), its body (body_resource.cpp) and this API's OpenAPI document (openapi.cpp)
void get_model(ApiContext& context, Call& call);
void get_body(ApiContext& context, Call& call);
void get_body_urdf(ApiContext& context, Call& call);
void put_body(ApiContext& context, Call& call);
void get_openapi(ApiContext& context, Call& call);

/// the live gait (gait_resource.cpp)
void get_gait(ApiContext& context, Call& call);
void put_gait(ApiContext& context, Call& call);

/// The gait the next change builds on: the one a waiting change ends with, else the walked one.
std::shared_ptr<const Solution> latest_gait(const ApiContext& context);

/// A change of the live gait asked for, checked: the gait asked for, the one it builds on, and
/// whether it starts from a reset.
struct GaitRequest {
  GaitParameters gait;
  std::shared_ptr<const Robot> robot;      // the body it is solved and walked on
  std::shared_ptr<const Solution> latest;  // the one a waiting change ends with if there is one, else the walked
  bool from_reset = false;                 // start the new gait from a reset instead of changing to it walking
};
/// The gait `body` asks for over the latest one accepted (a partial body keeps its other fields),
/// checked as PUT /api/gait checks it; nothing changes.
/// @throws ApiError 400 invalid_parameter or malformed_json, or ParameterError, naming the field.
GaitRequest gait_request(const ApiContext& context, const nlohmann::json& body, bool from_reset = false);
/// PUT /api/gait's work, on a worker thread (it solves): the gait solved (warm from the latest);
/// then, for a robot lying fallen or a request from a reset, walked from the start at once; else
/// planned as a change through gaits solved on the way (engine/gait_change.hpp), walked ahead, and
/// handed to the Director; announced on /ws. `by` names the request in announcements of refusals.
/// @throws InfeasibleGait (announced), ApiError 409 transition_refused when the change walked ahead
///   falls (announced; nothing changes), ApiError 422 when the solved gait cannot be walked live.
ApiResponse walk_gait(ApiContext& context, const GaitRequest& request, const std::string& by);

/// the live simulation (sim_resource.cpp)
void get_sim(ApiContext& context, Call& call);
void put_sim(ApiContext& context, Call& call);
/// The Director's commands for PUT /api/sim's body {"paused", "speed", "mismatch"}, checked; nothing
/// is posted. A mismatch is made into the robot simulated from `model` here, off the loop.
/// @throws ApiError 400 invalid_parameter, or ParameterError, naming the field.
std::vector<Command> sim_commands(const nlohmann::json& body, const Model& model);
void post_reset(ApiContext& context, Call& call);
void post_push(ApiContext& context, Call& call);

/// stateless solves (solve_resource.cpp)
void post_solve(ApiContext& context, Call& call);

/// sweep jobs (sweeps_resource.cpp)
void post_sweep(ApiContext& context, Call& call);
void list_sweeps(ApiContext& context, Call& call);
void get_sweep(ApiContext& context, Call& call);
void delete_sweep(ApiContext& context, Call& call);

/// Gait parameters of a request's "gait" field (absent: {}), partial over the latest live gait
/// accepted (the pending one if any, else the walked one), checked against the body's sole.
/// @throws ApiError 400 for a "gait" that is not an object; ParameterError as gait_from_json() and validate().
GaitParameters gait_over_latest(const ApiContext& context, const nlohmann::json& body);

/// searches for the cheapest gait (optimizations_resource.cpp)
void post_optimization(ApiContext& context, Call& call);
void list_optimizations(ApiContext& context, Call& call);
void get_optimization(ApiContext& context, Call& call);
void delete_optimization(ApiContext& context, Call& call);

/// saved gait parameters (presets_resource.cpp)
void list_presets(ApiContext& context, Call& call);
void get_preset(ApiContext& context, Call& call);
void put_preset(ApiContext& context, Call& call);
void delete_preset(ApiContext& context, Call& call);

/// recordings of the live walk (recordings_resource.cpp)
void get_recorder(ApiContext& context, Call& call);
void post_recorder_start(ApiContext& context, Call& call);
void post_recorder_stop(ApiContext& context, Call& call);
void post_recording(ApiContext& context, Call& call);
void list_recordings(ApiContext& context, Call& call);
void get_recording(ApiContext& context, Call& call);
void delete_recording(ApiContext& context, Call& call);

/// the paper's figures (figures_resource.cpp)
void get_figures(ApiContext& context, Call& call);

/// What GET /api/figures serves: figures.json of `bopbop figures`, made by the same function.
std::string paper_figures_body(const Robot& robot);

/// Answers with `body`, already JSON.
ApiResponse raw_json(std::string body);

}  // namespace bopbop::api
