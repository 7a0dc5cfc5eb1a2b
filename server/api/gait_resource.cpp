// GET and PUT /api/gait: the live gait.
#include "resources.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

namespace {

// The gait the next change builds on: the one waiting for the step boundary, else the walked one.
std::shared_ptr<const Solution> latest_gait(const ApiContext& context) {
  const SimStatus status = context.live.status();
  return status.next ? status.next : status.gait;
}

void announce_error(ApiContext& context, const std::string& code, const std::string& message) {
  context.broadcast.send_event(nlohmann::json{{"type", "error"}, {"code", code}, {"message", message}}.dump());
}

}  // namespace

void get_gait(ApiContext& context, Call& call) { call.respond(raw_json(*context.live.gait_body())); }

GaitChange gait_change(const ApiContext& context, const nlohmann::json& body) {
  GaitChange change;
  change.latest = latest_gait(context);
  change.gait = gait_from_json(body, change.latest->gait);
  validate(change.gait, context.robot.model.sole);
  return change;
}

ApiResponse walk_gait(ApiContext& context, const GaitChange& change, const std::string& by) {
  Solution solution;
  try {
    solution = context.workers.solve_warm(change.gait, *change.latest);
  } catch (const InfeasibleGait& e) {
    announce_error(context, "infeasible", by + " refused: " + e.what());
    throw;
  }
  auto solved = std::make_shared<const Solution>(std::move(solution));
  Command command;
  command.kind = Command::set_gait;
  command.gait = solved;
  try {
    context.live.post(command);
  } catch (const ParameterError& e) {
    // Solved, but not walkable live (say a ZMP segment shorter than a sample): the request was well-formed.
    throw ApiError(422, "infeasible", std::string("the solved gait cannot be walked live: ") + e.what());
  }
  nlohmann::json body = solved_gait_json(*solved);
  body["status"] = "pending";
  body["applies"] = "at the next step boundary";
  nlohmann::json message = body;
  message["type"] = "gait";
  context.broadcast.send_event(message.dump());
  return http::json_response(200, body);
}

// Partial bodies keep the fields of the latest gait accepted; the solve runs on a worker and only a
// solved gait reaches the Director, so a refused one leaves the walk untouched.
void put_gait(ApiContext& context, Call& call) {
  const GaitChange change = gait_change(context, http::json_body(call.request, true));
  context.workers.solve(call.request, call.respond,
                        [&context, change] { return walk_gait(context, change, "PUT /api/gait"); });
}

}  // namespace bopbop::api
