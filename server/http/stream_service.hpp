#pragma once
// What a WebSocket endpoint is above the transport (docs/architecture.md, "A state frame"): a
// StreamService that greets a client, hears what it sends and lets it go, and the StreamClient it
// talks to. Both live on the streams' one thread (stream_loop.hpp), so that a message reaches its
// clients with no lock and no allocation per client. No Beast here: the API implements services.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace bopbop::http {

/// A message serialised once and shared by every client it goes to. Data frames may be dropped
/// for a slow client (a newer one supersedes them); other messages may not. A binary message may
/// carry up to 16 bytes of its own per client (a header such as a subscription id), written in
/// the same WebSocket message before the shared bytes.
struct OutgoingMessage {
  std::shared_ptr<const std::string> text;  // the shared bytes (JSON text, or a binary payload)
  bool droppable = false;
  bool binary = false;
  std::uint8_t prefix_size = 0;              // bytes of `prefix` in use
  std::array<std::uint8_t, 16> prefix = {};  // per-client bytes before `text`
};

/// A stream's clients now, and what they were sent and lost since the start.
struct StreamCounters {
  std::atomic<long> clients{0};
  std::atomic<long> frames_sent{0}, frames_dropped{0}, messages_sent{0}, clients_evicted{0};
};

/// What the upgrade request said, kept for the service: the subprotocol chosen, the query and the
/// Authorization header (a client's credential, access_control.hpp).
struct ClientHandshake {
  std::string subprotocol;    // "" when the endpoint speaks none
  std::string query;          // after '?', still percent-encoded
  std::string authorization;  // the header as sent
};

/// A connected WebSocket client, as a service sees it. Streams' thread only.
class StreamClient {
 public:
  virtual ~StreamClient() = default;
  /// Queues `message`: one write in flight, a bounded queue behind it whose oldest droppable
  /// message gives way to a new one (counted); a client whose queue holds only undroppable
  /// messages and overflows is closed (counted as evicted). Never blocks, never throws.
  virtual void send(const OutgoingMessage& message) = 0;
  /// Closes with 1001 (going away); the service's leave() follows. Idempotent.
  virtual void close() = 0;
  virtual const ClientHandshake& handshake() const = 0;
};

/// What serves one WebSocket endpoint. Every call on the streams' thread.
class StreamService {
 public:
  virtual ~StreamService() = default;
  /// A client is connected: its first messages go now. `client` stays valid until leave().
  virtual void open(StreamClient& client) = 0;
  /// A whole message from the client (at most TransportLimits::client_message bytes).
  virtual void receive(StreamClient& client, std::string_view message, bool binary) = 0;
  /// The client is gone (closed by either side); called once per open().
  virtual void leave(StreamClient& client) = 0;
  /// The counters the sessions of this endpoint add to.
  virtual StreamCounters& counters() = 0;
};

}  // namespace bopbop::http
