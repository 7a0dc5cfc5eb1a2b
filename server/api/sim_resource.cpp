// GET and PUT /api/sim, POST /api/sim/reset and /api/sim/push: the live simulation.
#include "request_fields.hpp"
#include "resources.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <memory>
#include <vector>

namespace bopbop::api {

namespace {

using nlohmann::json;

// Who is in charge of the torques: the built-in control, or an external controller and its terms.
json controller_json(const ControllerStatus& c) {
  json out{{"in_charge", c.external ? "external" : "built-in"},
           {"released", c.released},
           {"answers", c.answers},  // the one in charge's, else the last one's
           {"misses", c.misses}};
  if (c.external) out.update(controller_settings_to_json(c.settings));
  return out;
}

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
          {"pending_steps", s.plan_steps},
          {"controller", controller_json(s.controller)},
          {"mismatch", s.mismatch ? mismatch_to_json(*s.mismatch) : json::array()},
          {"noise", s.noise ? noise_to_json(*s.noise) : json(nullptr)}};
}

// Posts `commands` and answers 200 once the loop has taken every one of them (at its next display
// tick), with the walk's state then: a read after the answer sees the change (read your writes).
// No thread waits: the last command taken sends the answer from the loop's thread.
void apply_then_answer(ApiContext& context, Call& call, std::vector<Command> commands, const json& applied,
                       const Robot* on = nullptr) {
  auto left = std::make_shared<std::atomic<std::size_t>>(commands.size());
  const http::Responder respond = call.respond;
  LiveSimulation& live = context.live;
  for (Command& command : commands) {
    command.taken = [left, respond, applied, &live] {
      if (--*left == 0)
        respond(
            http::json_response(200, {{"applied", applied}, {"sim", sim_json(live.status(), live.auto_reset_in())}}));
    };
    live.post(std::move(command), on);
  }
}

}  // namespace

void get_sim(ApiContext& context, Call& call) {
  call.respond(http::json_response(200, sim_json(context.live.status(), context.live.auto_reset_in())));
}

std::vector<Command> sim_commands(const json& body, const Model& model) {
  only_fields(body, {"paused", "speed", "mismatch", "noise"});
  if (body.empty())
    throw invalid("", "give paused (true or false), speed (0.1 to 4), mismatch, noise, or more than one");
  if (body.contains("paused") && !body.at("paused").is_boolean())
    throw invalid("paused", std::string("paused must be true or false, got ") + body.at("paused").type_name());
  std::vector<Command> commands;
  if (body.contains("speed")) {
    Command speed;
    speed.kind = Command::speed;
    speed.speed_factor = number_in(body.at("speed"), "speed", kSpeedFactor, "");
    commands.push_back(speed);
  }
  if (body.contains("mismatch"))  // ParameterError naming mismatch[i].field for a bad one
    commands.push_back(set_mismatch_command(model, mismatch_from_json(body.at("mismatch"))));
  if (body.contains("noise")) {  // ParameterError naming noise.field for a bad one
    const json& noise = body.at("noise");
    const SensorNoise n = noise.is_null() ? SensorNoise{} : noise_from_json(noise);
    commands.push_back(set_noise_command(noise.is_null() ? nullptr : &n));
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
  const std::shared_ptr<const Robot> robot = context.live.robot();  // a model error is made from its model
  apply_then_answer(context, call, sim_commands(body, robot->model), body, robot.get());
}

void post_reset(ApiContext& context, Call& call) {
  const json body = http::json_body(call.request, false);
  if (!body.is_null()) only_fields(body, {});
  Command command;
  command.kind = Command::reset;
  apply_then_answer(context, call, {command}, "reset");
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
  apply_then_answer(context, call, {command}, body);  // post() checks the magnitudes: ParameterError naming the field
}

}  // namespace bopbop::api
