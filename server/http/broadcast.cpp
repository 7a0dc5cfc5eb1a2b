#include "broadcast.hpp"

#include <vector>

namespace bopbop::http {

void Broadcast::join(MessageSink* key, std::weak_ptr<MessageSink> sink) {
  std::lock_guard<std::mutex> lock(mutex_);
  sinks_[key] = std::move(sink);
  clients_ = sinks_.size();
}

void Broadcast::leave(MessageSink* key) {
  std::lock_guard<std::mutex> lock(mutex_);
  sinks_.erase(key);
  clients_ = sinks_.size();
}

std::size_t Broadcast::clients() const { return clients_.load(); }

std::vector<std::weak_ptr<MessageSink>> Broadcast::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::weak_ptr<MessageSink>> sinks;
  sinks.reserve(sinks_.size());
  for (const auto& entry : sinks_) sinks.push_back(entry.second);
  return sinks;
}

void Broadcast::send(const OutgoingMessage& message) {
  for (const auto& weak : snapshot())
    if (const auto sink = weak.lock()) sink->deliver(message);
}

void Broadcast::close_all() {
  for (const auto& weak : snapshot())
    if (const auto sink = weak.lock()) sink->close();
}

}  // namespace bopbop::http
