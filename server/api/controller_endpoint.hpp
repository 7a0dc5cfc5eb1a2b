#pragma once
// /controller, the external controllers' WebSocket endpoint (docs/api.md, "External controllers"):
// one client at a time takes charge with a hello (its control rate, timing, what a miss does,
// whether the built-in feedback stays on, the sensors' noise); at each control instant the
// Director's thread sends it the sensor readings and the client answers with torques, which the
// ControllerLink hands back to the Director (engine/controller_port.hpp). A client that sends
// garbage, NaN or torques past kMaxControllerTorque, that disconnects or that falls silent in
// lock-step is refused with a reason, and the built-in control takes charge again.
#include "context.hpp"

#include "engine/controller_port.hpp"
#include "http/access_control.hpp"
#include "http/stream_loop.hpp"
#include "http/stream_service.hpp"

#include <nlohmann/json_fwd.hpp>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

namespace bopbop::api {

class ControllerLink;

class ControllerEndpoint : public http::StreamService {
 public:
  /// A lock-step controller silent this long is let go (the walk waits for it until then).
  static constexpr std::chrono::seconds kLockStepTimeout{2};

  /// Hands controllers to `context`'s live walk; sends on `loop`'s thread. All must outlive it.
  ControllerEndpoint(ApiContext& context, const http::AccessPolicy& access, http::StreamLoop& loop,
                     http::StreamCounters& counters);
  ~ControllerEndpoint() override;

  /// Any thread: the controller in charge, if any, is let go for `reason` (the server stopping, a
  /// change of body), which wakes a Director waiting for its answer; the client is told so in a
  /// refused message, and may say hello again.
  void release_all(const std::string& reason);

  void open(http::StreamClient& client) override;
  void receive(http::StreamClient& client, std::string_view message, bool binary) override;
  void leave(http::StreamClient& client) override;
  http::StreamCounters& counters() override { return counters_; }

 private:
  bool authorized(const http::StreamClient& client) const;
  void hello(http::StreamClient& client, const nlohmann::json& message);
  /// A refused message, which changes nothing (a client not in charge).
  void tell(http::StreamClient& client, const std::string& field, const std::string& reason);
  /// The same, and the client in charge loses its place.
  void refuse(http::StreamClient& client, const std::string& field, const std::string& reason);

  ApiContext& context_;
  const http::AccessPolicy& access_;
  http::StreamLoop& loop_;
  http::StreamCounters& counters_;
  std::mutex mutex_;                         // guards the two below (release_all comes from any thread)
  http::StreamClient* in_charge_ = nullptr;  // the client whose hello took the one place
  std::shared_ptr<ControllerLink> link_;     // its link once its hello was taken
  unsigned long charges_ = 0;                // hellos taken since the start: the current charge's number
};

}  // namespace bopbop::api
