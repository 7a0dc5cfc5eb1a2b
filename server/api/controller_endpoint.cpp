#include "controller_endpoint.hpp"

#include "json_appender.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <condition_variable>
#include <optional>

namespace bopbop::api {

using nlohmann::json;

namespace {

constexpr const char* kTokenNeeded =
    "taking charge needs the server's access token: connect to /controller?token=TOKEN (or send Authorization: "
    "Bearer TOKEN)";

std::shared_ptr<const std::string> shared(std::string text) {
  return std::make_shared<const std::string>(std::move(text));
}

JointValues values_of(const VecA& v) {
  JointValues out{};
  for (int j = 0; j < kActuated; ++j) out[j] = v[j];
  return out;
}

}  // namespace

/// The Director's side of the client in charge: exchange() runs on the Director's thread and
/// waits for deliver() or release(), which come from the streams' thread (or release_all's).
class ControllerLink : public ControllerPort {
 public:
  using Send = std::function<void(std::string)>;
  ControllerLink(const Model& model, ControllerSettings settings, Send send)
      : settings_(std::move(settings)), send_(std::move(send)) {
    for (const Joint& joint : model.joints) joint_keys_.push_back(quoted_key(joint.name));
  }

  ControllerAnswer exchange(const SensorReadings& readings, double budget) override {
    std::unique_lock<std::mutex> lock(mutex_);
    if (gone_) return {ControllerAnswer::released, {}, *gone_};
    awaiting_ = ++sequence_;
    answer_.reset();
    lock.unlock();
    send_(readings_json(readings, awaiting_));
    lock.lock();
    const bool lock_step = settings_.timing == ControllerTiming::lock_step;
    const auto wait = lock_step ? std::chrono::duration<double>(ControllerEndpoint::kLockStepTimeout)
                                : std::chrono::duration<double>(budget);
    const bool answered = cv_.wait_for(lock, wait, [this] { return answer_ || gone_; });
    if (gone_) return {ControllerAnswer::released, {}, *gone_};
    if (answered) return {ControllerAnswer::torques, ExternalTorque{*answer_, true}, ""};
    if (!lock_step) return {ControllerAnswer::missed, {}, ""};
    gone_ = "the controller did not answer within " + std::to_string(ControllerEndpoint::kLockStepTimeout.count()) +
            " s in lock-step";
    return {ControllerAnswer::released, {}, *gone_};
  }

  void fell(const std::string& reason) override { send_(json{{"type", "fell"}, {"reason", reason}}.dump()); }

  /// The answer to readings `sequence`; an answer to earlier readings (late) is dropped.
  void deliver(long sequence, const VecA& torque) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (sequence != awaiting_ || answer_) return;
    answer_ = torque;
    cv_.notify_all();
  }

  /// The client is gone or refused: the next exchange (or the one waiting) releases it.
  void release(const std::string& reason) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!gone_) gone_ = reason;
    cv_.notify_all();
  }

  const ControllerSettings& settings() const { return settings_; }

 private:
  // Every number with 12 significant digits: a controller differentiates some of them.
  std::string readings_json(const SensorReadings& r, long sequence) const {
    constexpr int d = 12;
    std::string out;
    out.reserve(1536);
    JsonAppender j(out);
    j.raw("{\"type\":\"readings\",\"seq\":").integer(sequence);
    j.raw(",\"time\":").number(r.time, 9).raw(",\"step\":").integer(r.step);
    j.raw(",\"support_foot\":\"").raw(side_name(r.support)).raw("\"");
    j.raw(",\"q\":").by_name(joint_keys_, values_of(r.q), d);
    j.raw(",\"qd\":").by_name(joint_keys_, values_of(r.qd), d);
    j.raw(",\"sole\":{\"cop\":").array(std::array<double, 2>{r.cop.x(), r.cop.y()}, d);
    j.raw(",\"normal_force\":").number(r.normal_force, d).raw("}");
    const Eigen::Quaterniond& o = r.trunk_orientation;
    j.raw(",\"imu\":{\"orientation\":").array(std::array<double, 4>{o.w(), o.x(), o.y(), o.z()}, d);
    j.raw(",\"rate\":").array(std::array<double, 3>{r.trunk_rate.x(), r.trunk_rate.y(), r.trunk_rate.z()}, d);
    j.raw("},\"reference\":{\"q\":").by_name(joint_keys_, values_of(r.reference_q), d);
    j.raw(",\"qd\":").by_name(joint_keys_, values_of(r.reference_qd), d);
    j.raw(",\"torque\":").by_name(joint_keys_, values_of(r.feed_forward), d).raw("}}");
    return out;
  }

  const ControllerSettings settings_;
  const Send send_;
  std::vector<std::string> joint_keys_;
  std::mutex mutex_;
  std::condition_variable cv_;
  long sequence_ = 0, awaiting_ = 0;
  std::optional<VecA> answer_;
  std::optional<std::string> gone_;
};

ControllerEndpoint::ControllerEndpoint(ApiContext& context, const http::AccessPolicy& access, http::StreamLoop& loop,
                                       http::StreamCounters& counters)
    : context_(context), access_(access), loop_(loop), counters_(counters) {}

ControllerEndpoint::~ControllerEndpoint() = default;

void ControllerEndpoint::release_all(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!link_) return;
  link_->release(reason);
  // The client is told on the streams' thread, and its place freed, if it still holds this charge.
  loop_.post([this, reason, link = link_] {
    std::lock_guard<std::mutex> lock(mutex_);
    if (link_ != link || !in_charge_) return;
    tell(*in_charge_, "", reason);
    link_.reset();
    in_charge_ = nullptr;
  });
}

bool ControllerEndpoint::authorized(const http::StreamClient& client) const {
  const http::ClientHandshake& handshake = client.handshake();
  return http::authorized(access_, http::websocket_credential(handshake.authorization, handshake.query));
}

void ControllerEndpoint::open(http::StreamClient& client) {
  if (!authorized(client)) tell(client, "token", kTokenNeeded);  // at once: its hello will be refused
}

// The place is taken by a hello, not by connecting: a client that connects and says nothing
// holds nothing.
void ControllerEndpoint::receive(http::StreamClient& client, std::string_view message, bool binary) {
  const json parsed = binary ? json() : json::parse(message.begin(), message.end(), nullptr, false);
  const bool well_formed = !binary && !parsed.is_discarded() && parsed.is_object() && parsed.contains("type");
  bool mine = false, free = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    mine = in_charge_ == &client;
    free = in_charge_ == nullptr;
  }
  if (!mine) {
    if (!well_formed || parsed["type"] != "hello")
      return tell(client, "", "this client is not in charge: send a hello");
    if (!authorized(client)) return tell(client, "token", kTokenNeeded);
    if (!free) return tell(client, "", "another controller is in charge");
    return hello(client, parsed);
  }
  if (!well_formed)
    return refuse(client, "", "a controller's message is one JSON object with a \"type\" (hello or torques)");
  if (parsed["type"] != "torques") return refuse(client, "type", "after the hello, a controller sends torques");
  if (!parsed.contains("seq") || !parsed["seq"].is_number_integer())
    return refuse(client, "seq", "torques need the seq of the readings they answer");
  VecA added;
  try {
    added = controller_torques_from_json(parsed.contains("torque") ? parsed["torque"] : json::object());
  } catch (const ParameterError& e) {
    return refuse(client, e.field(), e.what());
  }
  link_->deliver(parsed["seq"].get<long>(), added);
}

void ControllerEndpoint::hello(http::StreamClient& client, const json& message) {
  ControllerSettings settings;
  try {
    settings = controller_settings_from_json(message);
  } catch (const ParameterError& e) {
    return refuse(client, e.field(), e.what());
  }
  // What the link sends goes to this client while this charge lasts: a later client at the same
  // address, after this one left, has a charge of its own.
  unsigned long charge = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    charge = ++charges_;
  }
  const std::shared_ptr<const Robot> robot = context_.live.robot();
  auto link = std::make_shared<ControllerLink>(robot->model, settings, [this, c = &client, charge](std::string text) {
    loop_.post([this, c, charge, text = shared(std::move(text))] {
      std::lock_guard<std::mutex> lock(mutex_);
      if (in_charge_ == c && charges_ == charge && link_) c->send({text});
    });
  });
  Command take;
  take.kind = Command::take_control;
  take.controller = link;
  take.controller_settings = settings;
  try {
    context_.live.post(std::move(take));
  } catch (const ParameterError& e) {
    return tell(client, e.field(), e.what());
  } catch (const std::exception& e) {
    return tell(client, "", e.what());
  }
  json joints = json::array();
  for (const Joint& joint : robot->model.joints) joints.push_back(joint.name);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    in_charge_ = &client;
    link_ = link;
  }
  json welcome = controller_settings_to_json(settings);
  welcome["type"] = "welcome";
  welcome["motion_rate"] = context_.live.rates().motion;
  welcome["torque_limit"] = kMaxControllerTorque;
  welcome["joints"] = joints;
  client.send({shared(welcome.dump())});
}

void ControllerEndpoint::tell(http::StreamClient& client, const std::string& field, const std::string& reason) {
  client.send({shared(json{{"type", "refused"}, {"field", field}, {"reason", reason}}.dump())});
}

// The client in charge loses its place (the built-in control takes charge again) and is told why;
// it may close, or stay and say hello again. Streams' thread.
void ControllerEndpoint::refuse(http::StreamClient& client, const std::string& field, const std::string& reason) {
  tell(client, field, reason);
  std::lock_guard<std::mutex> lock(mutex_);
  if (in_charge_ != &client) return;
  if (link_) link_->release("the controller was refused: " + reason);
  link_.reset();
  in_charge_ = nullptr;
}

void ControllerEndpoint::leave(http::StreamClient& client) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (in_charge_ != &client) return;
  if (link_) link_->release("the controller disconnected");
  link_.reset();
  in_charge_ = nullptr;
}

}  // namespace bopbop::api
