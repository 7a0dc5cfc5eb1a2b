#include "foxglove_server.hpp"

#include "error_answers.hpp"
#include "foxglove_channels.hpp"
#include "foxglove_parameters.hpp"
#include "resources.hpp"

#include <nlohmann/json.hpp>

#include <limits>

namespace bopbop::api {

namespace {

using nlohmann::json;

enum StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

std::shared_ptr<const std::string> shared(std::string text) {
  return std::make_shared<const std::string>(std::move(text));
}

std::string server_info(const ApiContext& context) {
  return json{
      {"op", "serverInfo"},
      {"name", std::string("BopBop ") + BOPBOP_VERSION},
      {"capabilities", {"time", "parameters"}},
      {"supportedEncodings", {"json"}},
      {"metadata", {{"version", BOPBOP_VERSION}, {"display_rate", std::to_string(context.live.rates().display)}}},
      {"sessionId", context.session_id}}
      .dump();
}

std::string advertise(const Model& model) {
  json channels = json::array();
  for (const ChannelInfo& c : foxglove_channels(model))
    channels.push_back({{"id", c.id},
                        {"topic", c.topic},
                        {"encoding", "json"},
                        {"schemaName", c.schema_name},
                        {"schemaEncoding", "jsonschema"},
                        {"schema", c.schema.dump()}});
  return json{{"op", "advertise"}, {"channels", channels}}.dump();
}

// A uint32 field of a client's message, or nothing.
bool uint32_of(const json& object, const char* key, std::uint32_t& out) {
  if (!object.is_object() || !object.contains(key) || !object[key].is_number_integer()) return false;
  const auto value = object[key].get<long long>();
  if (value < 0 || value > std::numeric_limits<std::uint32_t>::max()) return false;
  out = static_cast<std::uint32_t>(value);
  return true;
}

const char* refusal(http::ChannelHub::Subscribed result) {
  switch (result) {
    case http::ChannelHub::Subscribed::unknown_channel: return "no channel with that id";
    case http::ChannelHub::Subscribed::id_in_use: return "the subscription id is in use";
    case http::ChannelHub::Subscribed::channel_taken: return "this client is already subscribed to that channel";
    case http::ChannelHub::Subscribed::ok: break;
  }
  return "";
}

}  // namespace

FoxgloveServer::FoxgloveServer(ApiContext& context, const http::AccessPolicy& access, http::StreamLoop& loop,
                               http::StreamCounters& counters)
    : context_(context),
      access_(access),
      loop_(loop),
      hub_(loop, kChannelCount),
      server_info_(shared(server_info(context))),
      advertise_(shared(advertise(context.live.robot()->model))),
      counters_(counters),
      robot_(context.live.robot()),
      writer_(std::make_unique<FoxgloveWriter>(robot_->model)),
      walked_(context.live.status().gait) {
  hub_.publish(kRobotDescription, 0, shared(FoxgloveWriter::robot_description(robot_->urdf)),
               http::ChannelHub::latched);
  hub_.publish(kGait, 0, shared(FoxgloveWriter::gait(*walked_, 0, 0.0)), http::ChannelHub::latched);
}

void FoxgloveServer::change_body(std::shared_ptr<const Robot> robot) {
  writer_ = std::make_unique<FoxgloveWriter>(robot->model);
  last_step_ = -1;
  hub_.publish(kRobotDescription, 0, shared(FoxgloveWriter::robot_description(robot->urdf)), http::ChannelHub::latched);
  loop_.post([this, advertised = shared(advertise(robot->model))] {
    advertise_ = advertised;
    hub_.close_all();
  });
  robot_ = std::move(robot);
}

const std::vector<std::string>& FoxgloveServer::subprotocols() {
  static const std::vector<std::string> spoken{"foxglove.websocket.v1", "foxglove.sdk.v1"};
  return spoken;
}

void FoxgloveServer::open(http::StreamClient& client) {
  serials_[&client] = next_serial_++;
  counters_.clients = static_cast<long>(serials_.size());
  client.send({server_info_, false});
  client.send({advertise_, false});
  hub_.join(client);
}

void FoxgloveServer::leave(http::StreamClient& client) {
  serials_.erase(&client);
  counters_.clients = static_cast<long>(serials_.size());
  hub_.leave(client);
}

// Binary messages would be client publishing or service calls, neither of which is advertised.
void FoxgloveServer::receive(http::StreamClient& client, std::string_view message, bool binary) {
  if (binary)
    return status(client, kError,
                  "binary messages are not taken: this server advertises neither clientPublish nor services");
  const json parsed = json::parse(message.begin(), message.end(), nullptr, false);
  if (parsed.is_discarded()) return status(client, kError, "malformed JSON: a client message is one JSON object");
  if (!parsed.is_object() || !parsed.contains("op") || !parsed["op"].is_string())
    return status(client, kError, "a client message is a JSON object with a string \"op\"");
  handle(client, parsed);
}

void FoxgloveServer::handle(http::StreamClient& client, const json& message) {
  const std::string op = message["op"].get<std::string>();
  if (op == "subscribe") return subscribe(client, message);
  if (op == "unsubscribe") return unsubscribe(client, message);
  if (op == "getParameters") return get_parameters(client, message);
  if (op == "setParameters") return set_parameters(client, message);
  status(client, kWarning, "op " + op + " is not supported (capabilities: time, parameters)");
}

void FoxgloveServer::subscribe(http::StreamClient& client, const json& message) {
  if (!message.contains("subscriptions") || !message["subscriptions"].is_array())
    return status(client, kError, "subscribe needs subscriptions: [{id, channelId}]");
  for (const json& s : message["subscriptions"]) {
    std::uint32_t id = 0, channel = 0;
    if (!uint32_of(s, "id", id) || !uint32_of(s, "channelId", channel)) {
      status(client, kError, "a subscription is {id, channelId}, both unsigned 32-bit integers: " + s.dump());
      continue;
    }
    const auto result = hub_.subscribe(client, id, channel);
    if (result != http::ChannelHub::Subscribed::ok)
      status(client, kError,
             "subscription " + std::to_string(id) + " to channel " + std::to_string(channel) +
                 " refused: " + refusal(result));
  }
}

void FoxgloveServer::unsubscribe(http::StreamClient& client, const json& message) {
  if (!message.contains("subscriptionIds") || !message["subscriptionIds"].is_array())
    return status(client, kError, "unsubscribe needs subscriptionIds: [id, ...]");
  for (const json& id : message["subscriptionIds"]) {
    const json wrapped{{"id", id}};
    std::uint32_t subscription = 0;
    if (!uint32_of(wrapped, "id", subscription) || !hub_.unsubscribe(client, subscription))
      status(client, kWarning, "no subscription " + id.dump() + " to unsubscribe");
  }
}

void FoxgloveServer::get_parameters(http::StreamClient& client, const json& message) {
  std::vector<std::string> names;
  if (message.contains("parameterNames") && message["parameterNames"].is_array())
    for (const json& name : message["parameterNames"])
      if (name.is_string()) names.push_back(name.get<std::string>());
  send_parameters(client, names, message.contains("id") ? message["id"] : json(), json::object());
}

// parameterValues of `names` (all when empty), answering the request `id` (none when null), with
// the values just `accepted` ({name: value}) over the Director's.
void FoxgloveServer::send_parameters(http::StreamClient& client, const std::vector<std::string>& names, const json& id,
                                     const json& accepted) {
  const SimStatus sim = context_.live.status();
  const GaitParameters& gait = (sim.next ? sim.next : sim.gait)->gait;
  json answer{{"op", "parameterValues"}, {"parameters", parameter_values(gait, sim, names, accepted)}};
  if (!id.is_null()) answer["id"] = id;
  client.send({shared(answer.dump()), false});
}

void FoxgloveServer::set_parameters(http::StreamClient& client, const json& message) {
  const json id = message.contains("id") ? message["id"] : json();
  const http::ClientHandshake& handshake = client.handshake();
  if (!http::authorized(access_, http::websocket_credential(handshake.authorization, handshake.query))) {
    status(client, kError,
           "setParameters needs the server's access token: connect to /foxglove?token=TOKEN (or send Authorization: "
           "Bearer TOKEN)");
    return send_parameters(client, {}, id, json::object());  // Foxglove shows its guess until told
  }
  ParameterBodies bodies;
  std::vector<Command> sim;
  GaitRequest gait;
  const std::shared_ptr<const Robot> robot = context_.live.robot();  // a model error is made from its model
  try {
    bodies = parameter_bodies(message.contains("parameters") ? message["parameters"] : json());
    if (!bodies.sim.empty()) sim = sim_commands(bodies.sim, robot->model);
    if (!bodies.gait.empty()) gait = gait_request(context_, bodies.gait);
  } catch (...) {
    return answer(client, id, answer_for(std::current_exception(), {0, "setParameters", "/foxglove"}), {});
  }
  const json accepted = bodies.values();
  if (bodies.gait.empty()) {
    try {
      for (const Command& command : sim) context_.live.post(command, robot.get());
    } catch (...) {
      return answer(client, id, answer_for(std::current_exception(), {0, "setParameters", "/foxglove"}), {});
    }
    return answer(client, id, http::json_response(202, json::object()), accepted);
  }
  // Solved on a worker as PUT /api/gait is; the simulation's change is posted only once the gait
  // is taken, so that a refused gait changes nothing.
  const unsigned long serial = serials_[&client];
  http::ApiRequest line;
  line.method = "setParameters";
  line.path = "/foxglove";
  auto respond = [this, client = &client, serial, id, accepted](http::ApiResponse response) {
    loop_.post([this, client, serial, id, accepted, response = std::move(response)]() mutable {
      const auto found = serials_.find(client);
      if (found != serials_.end() && found->second == serial) answer(*client, id, response, accepted);
    });
  };
  try {
    context_.workers.solve(line, respond, [this, gait, sim, robot] {
      http::ApiResponse response = walk_gait(context_, gait, "setParameters");
      for (const Command& command : sim) context_.live.post(command, robot.get());
      return response;
    });
  } catch (...) {
    answer(client, id, answer_for(std::current_exception(), {0, "setParameters", "/foxglove"}), {});
  }
}

// The answer of the REST function a setParameters went through, as Foxglove hears it: a
// refusal is an error status naming the parameter and its range, then the values as they are (so
// that Foxglove, which shows its guess before the answer, is put right); an acceptance, the
// values with those `accepted`.
void FoxgloveServer::answer(http::StreamClient& client, const json& id, const http::ApiResponse& response,
                            const json& accepted) {
  const bool refused = response.status >= 300;
  if (refused) {
    const json body = json::parse(response.body, nullptr, false);
    const json error = body.is_object() && body.contains("error") ? body["error"] : json::object();
    const std::string field = error.value("field", "");
    status(client, kError,
           "setParameters refused" + (field.empty() ? "" : " (" + parameter_of_field(field) + ")") + ": " +
               error.value("message", response.body));
  }
  send_parameters(client, {}, id, refused ? json::object() : accepted);
}

void FoxgloveServer::status(http::StreamClient& client, int level, const std::string& text) {
  client.send({shared(json{{"op", "status"}, {"level", level}, {"message", text}}.dump()), false});
}

void FoxgloveServer::on_frame(const Frame& frame) {
  const std::string& marks = writer_->ground_marks(frame);  // every frame: the trail is made of them
  const std::vector<WalkEvent>& events =
      writer_->events(frame, [this] { return context_.live.status().tipping_reason; });
  if (counters_.clients.load(std::memory_order_relaxed) == 0) return;
  const std::uint64_t time = foxglove_time(frame.time);
  hub_.send_all({shared(http::ChannelHub::time_message(time)), true, true});
  if (hub_.has_subscribers(kTransforms)) publish(kTransforms, frame, writer_->transforms(frame));
  if (hub_.has_subscribers(kJointStates)) publish(kJointStates, frame, writer_->joint_states(frame));
  if (hub_.has_subscribers(kPower)) publish(kPower, frame, writer_->power(frame));
  if (hub_.has_subscribers(kGroundMarks)) publish(kGroundMarks, frame, marks);
  for (const WalkEvent& event : events)
    hub_.publish(kEvents, time, shared(FoxgloveWriter::event(event, frame)), http::ChannelHub::kept);
  if (frame.step != last_step_) publish_gait_if_taken(frame);
}

void FoxgloveServer::publish(FoxgloveChannel channel, const Frame& frame, std::string payload) {
  hub_.publish(channel, foxglove_time(frame.time), shared(std::move(payload)), http::ChannelHub::droppable);
}

// A new gait is taken only at a step boundary, so the status is looked at only there.
void FoxgloveServer::publish_gait_if_taken(const Frame& frame) {
  last_step_ = frame.step;
  const SimStatus status = context_.live.status();
  if (!status.gait || status.gait == walked_) return;
  walked_ = status.gait;
  const std::uint64_t time = foxglove_time(frame.time);
  hub_.publish(kGait, time, shared(FoxgloveWriter::gait(*walked_, frame.step, frame.time)), http::ChannelHub::latched);
  hub_.publish(kEvents, time, shared(FoxgloveWriter::event(FoxgloveWriter::gait_taken(*walked_), frame)),
               http::ChannelHub::kept);
}

}  // namespace bopbop::api
