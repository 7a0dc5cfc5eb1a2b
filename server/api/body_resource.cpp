// GET and PUT /api/body, GET /api/body/urdf: the body the server walks and solves on.
#include "request_fields.hpp"
#include "resources.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

namespace {

using nlohmann::json;

// The body asked for, made and checked (a URDF of one's own: load_model()'s checks, naming the
// link or joint at fault).
ServedBody body_asked(const ApiContext& context, json request) {
  request.erase("gait");
  try {
    return served_body(request, context.models);
  } catch (const ModelError& e) {
    throw ApiError(422, "invalid_body", e.what(), "urdf");
  }
}

// The gait the new body walks from the start: `gait` (partial, over the one the walk heads for)
// solved on it. A body that cannot walk it (a foot shorter than the ZMP schedule, hips too wide for
// the ZMP to stay in the sole) is refused with the reason.
std::shared_ptr<const Solution> gait_on(const ApiContext& context, const Robot& robot, const json& gait) {
  const GaitParameters asked = gait_from_json(gait, latest_gait(context)->gait);
  validate(asked);  // the gait's own ranges: a bad request (400), whatever the body
  try {
    validate(asked, robot.model.sole);
    return std::make_shared<const Solution>(solve_gait(robot.model, robot.human, asked));
  } catch (const ParameterError& e) {
    throw ApiError(422, "body_cannot_walk", "this body cannot walk the gait: " + std::string(e.what()), e.field());
  } catch (const InfeasibleGait& e) {
    throw ApiError(422, "body_cannot_walk", "this body cannot walk the gait: " + std::string(e.what()));
  }
}

}  // namespace

void get_body(ApiContext& context, Call& call) {
  call.respond(http::json_response(200, body_json(*context.body.get())));
}

void get_body_urdf(ApiContext& context, Call& call) {
  ApiResponse response;
  response.content_type = "application/xml; charset=utf-8";
  response.body = context.robot()->urdf;
  call.respond(std::move(response));
}

// Made, solved and walked on a worker (a body is a URDF and a solve: milliseconds); the walk
// starts again on it, and every stream follows.
void put_body(ApiContext& context, Call& call) {
  const json request = http::json_body(call.request, true);
  if (request.contains("gait") && !request.at("gait").is_object())
    throw invalid("gait", "gait must be an object of gait parameters (a partial one keeps the live gait's)");
  context.workers.solve(call.request, call.respond, [&context, request] {
    ServedBody body = body_asked(context, request);
    std::shared_ptr<const Solution> gait = gait_on(context, *body.robot, request.value("gait", json::object()));
    context.change_body(std::move(body), std::move(gait));
    json answer = body_json(*context.body.get());
    answer["gait"] = solved_gait_json(*context.live.status().gait);
    return http::json_response(200, answer);
  });
}

}  // namespace bopbop::api
