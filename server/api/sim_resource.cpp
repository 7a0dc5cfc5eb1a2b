// GET and PUT /api/sim, POST /api/sim/reset and /api/sim/push: the live simulation.
#include "request_fields.hpp"
#include "resources.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace bopbop::api {

namespace {

using nlohmann::json;

json sim_json(const SimStatus& s, std::optional<double> auto_reset_in) {
  return {{"state", s.paused ? "paused" : "running"},
          {"paused", s.paused},
          {"speed", s.speed},
          {"time", s.time},
          {"step", s.step},
          {"support_foot", side_name(s.support)},
          {"walk", walk_state_name(s.walk)},
          {"tipping", s.tipping},
          {"tipping_reason", s.tipping_reason},
          {"fall", s.fall ? fall_json(*s.fall) : json(nullptr)},
          {"auto_reset_in", auto_reset_in ? json(*auto_reset_in) : json(nullptr)},
          {"gait_pending", s.next != nullptr},
          {"pending_steps", s.plan_steps}};
}

// 202: the command is in the Director's mailbox and applies at its next display tick.
ApiResponse accepted(const json& command) {
  return http::json_response(202, {{"accepted", command}, {"applies", "at the next display tick"}});
}

}  // namespace

void get_sim(ApiContext& context, Call& call) {
  call.respond(http::json_response(200, sim_json(context.live.status(), context.live.auto_reset_in())));
}

std::vector<Command> sim_commands(const json& body) {
  only_fields(body, {"paused", "speed"});
  if (body.empty()) throw invalid("", "give paused (true or false), speed (0.1 to 4) or both");
  if (body.contains("paused") && !body.at("paused").is_boolean())
    throw invalid("paused", std::string("paused must be true or false, got ") + body.at("paused").type_name());
  std::vector<Command> commands;
  if (body.contains("speed")) {
    Command speed;
    speed.kind = Command::speed;
    speed.speed_factor = number_in(body.at("speed"), "speed", kSpeedFactor, "");
    commands.push_back(speed);
  }
  if (body.contains("paused")) {
    Command pause;
    pause.kind = body.at("paused").get<bool>() ? Command::pause : Command::resume;
    commands.push_back(pause);
  }
  return commands;
}

void put_sim(ApiContext& context, Call& call) {
  const json body = http::json_body(call.request, true);
  for (const Command& command : sim_commands(body)) context.live.post(command);
  call.respond(accepted(body));
}

void post_reset(ApiContext& context, Call& call) {
  const json body = http::json_body(call.request, false);
  if (!body.is_null()) only_fields(body, {});
  Command command;
  command.kind = Command::reset;
  context.live.post(command);
  call.respond(accepted("reset"));
}

void post_push(ApiContext& context, Call& call) {
  const json body = http::json_body(call.request, true);
  only_fields(body, {"force", "duration"});
  required_fields(body, {"force", "duration"});
  const json& force = body.at("force");
  if (!force.is_array() || force.size() != 3 ||
      !std::all_of(force.begin(), force.end(), [](const json& v) { return v.is_number(); }))
    throw invalid("force", "force must be [x, y, z] in N (world frame)");
  Command command;
  command.kind = Command::push;
  for (std::size_t i = 0; i < 3; ++i) command.force[i] = finite_number(force[i], "force");
  command.duration = finite_number(body.at("duration"), "duration");
  context.live.post(command);  // the Director checks the magnitudes: ParameterError naming the field
  call.respond(accepted(body));
}

}  // namespace bopbop::api
