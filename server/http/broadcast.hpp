#pragma once
// The /ws stream: every client gets the hello, then every message (Beast's chat-multi example,
// on the streams' thread of stream_loop.hpp). send() may be called from any thread: it hands
// the shared message to the streams' thread, which queues it at each client with no lock and no
// allocation per client.
#include "stream_loop.hpp"
#include "stream_service.hpp"

#include <cstddef>
#include <memory>
#include <string>
#include <unordered_set>

namespace bopbop::http {

class Broadcast : public StreamService {
 public:
  /// Clients are served on `loop`'s thread; `loop` must outlive the broadcast's use.
  explicit Broadcast(StreamLoop& loop) : loop_(loop) {}

  /// The first message every client gets (set before the server starts).
  void set_hello(std::shared_ptr<const std::string> hello) { hello_ = std::move(hello); }

  std::size_t clients() const { return static_cast<std::size_t>(counters_.clients.load()); }
  bool has_clients() const { return counters_.clients.load(std::memory_order_relaxed) > 0; }

  /// To every client; any thread.
  void send(OutgoingMessage message);
  /// A state frame (droppable for a slow client); any thread.
  void send_state(std::string frame) { send({std::make_shared<const std::string>(std::move(frame)), true}); }
  /// An announcement (never dropped); any thread.
  void send_event(std::string message) { send({std::make_shared<const std::string>(std::move(message)), false}); }
  /// A going-away close to every client; any thread.
  void close_all();

  void open(StreamClient& client) override;
  void receive(StreamClient&, std::string_view, bool) override {}  // the stream is server to client
  void leave(StreamClient& client) override;
  StreamCounters& counters() override { return counters_; }
  const StreamCounters& counters() const { return counters_; }

 private:
  StreamLoop& loop_;
  std::shared_ptr<const std::string> hello_;
  std::unordered_set<StreamClient*> clients_set_;  // streams' thread only
  StreamCounters counters_;
};

}  // namespace bopbop::http
