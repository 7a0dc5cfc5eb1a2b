#pragma once
// The transport half of the Foxglove WebSocket protocol (foxglove.websocket.v1; docs/foxglove.md):
// which client is subscribed to which channel under which of its own subscription ids, and the
// binary framing of what they are sent, little-endian: message data (opcode 1, the subscription
// id as uint32, a timestamp in ns as uint64, the payload) and time (opcode 2, ns as uint64).
// Channels are numbers here; what they carry is the API's. Subscriptions change on the streams'
// thread (the service hears them there); publishing works from any thread and reaches each
// subscriber with the one shared payload and its own 13-byte header, no allocation per client.
#include "stream_loop.hpp"
#include "stream_service.hpp"

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace bopbop::http {

class ChannelHub {
 public:
  /// Channels 1 to `channels`; clients served on `loop`'s thread (which must outlive its use).
  ChannelHub(StreamLoop& loop, std::uint32_t channels);

  /// Why a subscription was refused, or `ok`.
  enum class Subscribed { ok, unknown_channel, id_in_use, channel_taken };

  /// Streams' thread: a client joins (it gets nothing until it subscribes) and leaves.
  void join(StreamClient& client);
  void leave(StreamClient& client);
  /// Streams' thread: `client` takes `channel` under its id `subscription`; a latched channel's
  /// last message follows at once. A client has one subscription per channel, and an id once.
  Subscribed subscribe(StreamClient& client, std::uint32_t subscription, std::uint32_t channel);
  /// Streams' thread: false when the client has no such subscription.
  bool unsubscribe(StreamClient& client, std::uint32_t subscription);

  /// How a message is delivered: `droppable` may be lost by a slow client (a newer one supersedes
  /// it), `kept` may not, `latched` may not and goes to later subscribers too (the channel's last).
  enum Delivery { droppable, kept, latched };
  /// Any thread: `payload` on `channel` at `time_ns`, to each of its subscribers.
  void publish(std::uint32_t channel, std::uint64_t time_ns, std::shared_ptr<const std::string> payload,
               Delivery delivery);
  /// Any thread: the same message to every client (text messages, time).
  void send_all(OutgoingMessage message);
  /// Any thread: a going-away close to every client.
  void close_all();

  /// Any thread: whether anyone is subscribed to `channel` (to skip serialising it).
  bool has_subscribers(std::uint32_t channel) const;

  /// A binary time message (opcode 2): the server's clock, ns.
  static std::string time_message(std::uint64_t time_ns);

 private:
  struct Subscription {
    std::uint32_t id, channel;
  };
  struct Latched {
    std::uint64_t time_ns = 0;
    std::shared_ptr<const std::string> payload;
  };
  static OutgoingMessage message_data(std::uint32_t subscription, std::uint64_t time_ns,
                                      const std::shared_ptr<const std::string>& payload, bool droppable);
  void deliver(std::uint32_t channel, std::uint64_t time_ns, const std::shared_ptr<const std::string>& payload,
               bool droppable);
  bool known(std::uint32_t channel) const { return channel >= 1 && channel <= latched_.size(); }

  StreamLoop& loop_;
  /// Streams' thread only: each client's subscriptions, and the latched channels' last messages.
  std::unordered_map<StreamClient*, std::vector<Subscription>> clients_map_;
  std::vector<Latched> latched_;                     // by channel - 1
  std::unique_ptr<std::atomic<int>[]> subscribers_;  // by channel - 1: subscriptions, read anywhere
};

}  // namespace bopbop::http
