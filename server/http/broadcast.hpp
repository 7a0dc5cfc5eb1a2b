#pragma once
// The registry of WebSocket clients and the one place messages fan out from (Beast's
// chat-multi example). Its mutex guards only the registry: sending happens after it is
// released, so a slow client never holds up the loop that produces frames.
#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

namespace bopbop::http {

/// A message serialised once and shared by every client it goes to. State frames may be
/// dropped for a slow client (a newer one supersedes them); other messages may not.
struct OutgoingMessage {
  std::shared_ptr<const std::string> text;
  bool droppable = false;
};

/// A client of the stream, as the registry sees it (the WebSocket session).
class MessageSink {
 public:
  virtual ~MessageSink() = default;
  virtual void deliver(const OutgoingMessage& message) = 0;  // any thread; must not block
  virtual void close() = 0;                                  // any thread: a going-away close
};

struct StreamCounters {
  std::atomic<long> frames_sent{0}, frames_dropped{0}, messages_sent{0}, clients_evicted{0};
};

class Broadcast {
 public:
  void join(MessageSink* key, std::weak_ptr<MessageSink> sink);
  void leave(MessageSink* key);
  std::size_t clients() const;
  bool has_clients() const { return clients_.load(std::memory_order_relaxed) > 0; }

  void send(const OutgoingMessage& message);
  void send_state(std::string frame) { send({std::make_shared<const std::string>(std::move(frame)), true}); }
  void send_event(std::string message) { send({std::make_shared<const std::string>(std::move(message)), false}); }
  void close_all();

  StreamCounters& counters() { return counters_; }
  const StreamCounters& counters() const { return counters_; }

 private:
  std::vector<std::weak_ptr<MessageSink>> snapshot() const;

  mutable std::mutex mutex_;
  std::unordered_map<MessageSink*, std::weak_ptr<MessageSink>> sinks_;
  std::atomic<std::size_t> clients_{0};
  StreamCounters counters_;
};

}  // namespace bopbop::http
