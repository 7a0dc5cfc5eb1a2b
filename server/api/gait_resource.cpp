// GET and PUT /api/gait: the live gait.
#include "request_fields.hpp"
#include "resources.hpp"

#include "engine/gait_change.hpp"
#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

namespace {

using nlohmann::json;

void announce(ApiContext& context, const json& message) { context.broadcast.send_event(message.dump()); }

void announce_error(ApiContext& context, const std::string& code, const std::string& message) {
  announce(context, {{"type", "error"}, {"code", code}, {"message", message}});
}

// `?from=reset`: start the new gait from a reset rather than change to it while walking.
bool from_reset(const ApiRequest& request) {
  bool reset = false;
  for (const auto& [key, value] : query_of(request.query, {"from"})) {
    if (value != "reset")
      throw invalid("from", "from must be reset (start the new gait from a reset), got '" + value + "'");
    reset = true;
  }
  return reset;
}

// The solved gait walked from the start, now.
ApiResponse restart_with(ApiContext& context, const Robot& robot, const std::shared_ptr<const Solution>& solved,
                         const std::string& why) {
  Command command;
  command.kind = Command::restart;
  command.plan = {solved};
  json body = solved_gait_json(*solved);
  body["status"] = "walking";
  body["steps"] = 0;
  body["applies"] = "now, from the start: " + why;
  json message = body;
  message["type"] = "gait";
  message["step"] = 0;
  message["steps_left"] = 0;
  context.live.apply(command, message.dump(), &robot);
  return http::json_response(200, body);
}

// The solved gait planned as a change from the walk as it is, tried ahead, then posted; refused
// with the reason (and nothing changed) when walking it ahead makes the robot fall.
ApiResponse change_to(ApiContext& context, const Robot& robot, const std::shared_ptr<const Solution>& solved,
                      const std::string& by) {
  const GaitChange change = plan_gait_change(robot, context.live.snapshot(&robot), solved);
  if (!change.walkable) {
    const std::string message = "this change cannot be walked from the walk as it is: " + change.reason +
                                ". The walk goes on with its gait; PUT /api/gait?from=reset starts the new gait from "
                                "a reset";
    announce_error(context, "transition_refused", by + " refused: " + message);
    throw ApiError(409, "transition_refused", message);
  }
  Command command;
  command.kind = Command::set_gait;
  command.plan = change.plan;
  json body = solved_gait_json(*solved);
  body["status"] = "pending";
  body["steps"] = change.plan.size();
  body["applies"] = change.plan.size() == 1 ? std::string("at the next step boundary")
                                            : "over the next " + std::to_string(change.plan.size()) +
                                                  " steps, through gaits solved on the way";
  json message = body;
  message["type"] = "gait";
  context.live.apply(command, message.dump(), &robot);
  return http::json_response(200, body);
}

}  // namespace

std::shared_ptr<const Solution> latest_gait(const ApiContext& context) {
  const SimStatus status = context.live.status();
  return status.next ? status.next : status.gait;
}

void get_gait(ApiContext& context, Call& call) { call.respond(raw_json(*context.live.gait_body())); }

GaitRequest gait_request(const ApiContext& context, const json& body, bool reset) {
  GaitRequest request;
  request.robot = context.live.robot();
  request.latest = latest_gait(context);
  request.gait = gait_from_json(body, request.latest->gait);
  request.from_reset = reset;
  validate(request.gait, request.robot->model.sole);
  return request;
}

ApiResponse walk_gait(ApiContext& context, const GaitRequest& request, const std::string& by) {
  std::shared_ptr<const Solution> solved;
  try {
    solved =
        std::make_shared<const Solution>(context.workers.solve_warm(*request.robot, request.gait, *request.latest));
  } catch (const InfeasibleGait& e) {
    announce_error(context, "infeasible", by + " refused: " + e.what());
    throw;
  }
  try {
    const Robot& robot = *request.robot;
    if (request.from_reset) return restart_with(context, robot, solved, "as asked (from=reset)");
    if (context.live.status().tipping) return restart_with(context, robot, solved, "BopBop had fallen");
    return change_to(context, robot, solved, by);
  } catch (const ParameterError& e) {
    // Solved, but not walkable live (say a ZMP segment shorter than a sample): the request was well-formed.
    throw ApiError(422, "infeasible", std::string("the solved gait cannot be walked live: ") + e.what());
  }
}

// Partial bodies keep the fields of the latest gait accepted; the solve runs on a worker and only a
// solved gait whose change was walked ahead reaches the Director, so a refused one leaves the walk
// untouched. A fallen robot, or ?from=reset, starts the new gait from a reset.
void put_gait(ApiContext& context, Call& call) {
  const GaitRequest request = gait_request(context, http::json_body(call.request, true), from_reset(call.request));
  context.workers.solve(call.request, call.respond,
                        [&context, request] { return walk_gait(context, request, "PUT /api/gait"); });
}

}  // namespace bopbop::api
