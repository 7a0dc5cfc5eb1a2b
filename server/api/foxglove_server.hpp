#pragma once
// The Foxglove WebSocket protocol beside /ws (docs/foxglove.md): serverInfo and the advertised
// channels on connect, the client's subscribe and unsubscribe, message data and the simulated
// clock (the `time` capability) from every frame of the live walk, and getParameters and
// setParameters on the live gait and simulation (the `parameters` capability) through the same
// checks as PUT /api/gait and PUT /api/sim, and the same access token. The subscriptions and
// the binary framing are the transport's (http/channel_hub.hpp); the channels and their
// messages, foxglove_channels.hpp and foxglove_messages.hpp.
#include "context.hpp"
#include "foxglove_channels.hpp"
#include "foxglove_messages.hpp"

#include "http/access_control.hpp"
#include "http/channel_hub.hpp"
#include "http/stream_loop.hpp"
#include "http/stream_service.hpp"

#include <nlohmann/json_fwd.hpp>

#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace bopbop::api {

class FoxgloveServer : public http::StreamService {
 public:
  /// Serves `context`'s live walk on `loop`'s thread, counting in `counters`. Every argument must
  /// outlive the server's use.
  FoxgloveServer(ApiContext& context, const http::AccessPolicy& access, http::StreamLoop& loop,
                 http::StreamCounters& counters);

  /// The subprotocols it speaks, in the order it prefers them when a client offers both.
  static const std::vector<std::string>& subprotocols();

  /// The Director's thread: the clock, then each subscribed channel's message, for `frame`.
  void on_frame(const Frame& frame);
  /// Any thread: a going-away close to every client.
  void close_all() { hub_.close_all(); }
  /// While the live loop is stopped for a change of body: the channels, the messages and the
  /// latched /robot_description follow `robot`, and every client is closed, to connect again to
  /// the new body's channels (Foxglove reconnects by itself).
  void change_body(std::shared_ptr<const Robot> robot);

  void open(http::StreamClient& client) override;
  void receive(http::StreamClient& client, std::string_view message, bool binary) override;
  void leave(http::StreamClient& client) override;
  http::StreamCounters& counters() override { return counters_; }

 private:
  void handle(http::StreamClient& client, const nlohmann::json& message);
  void subscribe(http::StreamClient& client, const nlohmann::json& message);
  void unsubscribe(http::StreamClient& client, const nlohmann::json& message);
  void get_parameters(http::StreamClient& client, const nlohmann::json& message);
  void set_parameters(http::StreamClient& client, const nlohmann::json& message);
  void send_parameters(http::StreamClient& client, const std::vector<std::string>& names, const nlohmann::json& id,
                       const nlohmann::json& accepted);
  void answer(http::StreamClient& client, const nlohmann::json& id, const http::ApiResponse& response,
              const nlohmann::json& accepted);
  void status(http::StreamClient& client, int level, const std::string& text);
  void publish(FoxgloveChannel channel, const Frame& frame, std::string payload);
  void publish_gait_if_taken(const Frame& frame);

  ApiContext& context_;
  const http::AccessPolicy& access_;
  http::StreamLoop& loop_;
  http::ChannelHub hub_;
  std::shared_ptr<const std::string> server_info_, advertise_;
  http::StreamCounters& counters_;
  /// Streams' thread: each client's number, so that a late answer finds its client or none.
  std::unordered_map<http::StreamClient*, unsigned long> serials_;
  unsigned long next_serial_ = 1;
  /// Director's thread:
  std::shared_ptr<const Robot> robot_;  // the body writer_ writes (it refers to its model)
  std::unique_ptr<FoxgloveWriter> writer_;
  std::shared_ptr<const Solution> walked_;
  long last_step_ = -1;
};

}  // namespace bopbop::api
