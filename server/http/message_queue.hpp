#pragma once
// A client's queue of messages waiting to be written: a ring of fixed capacity, allocated once,
// so that queueing a frame allocates nothing. When it is full the oldest droppable message gives
// way (WebSocketSession counts it).
#include "stream_service.hpp"

#include <cstddef>
#include <vector>

namespace bopbop::http {

class MessageQueue {
 public:
  /// Room for `capacity` messages (at least one).
  explicit MessageQueue(std::size_t capacity) : ring_(capacity > 0 ? capacity : 1) {}

  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == ring_.size(); }
  std::size_t size() const { return size_; }

  /// Appends; the caller makes room first (full() is false).
  void push(const OutgoingMessage& message) {
    ring_[(first_ + size_) % ring_.size()] = message;
    ++size_;
  }
  /// Removes and returns the oldest; the queue must not be empty.
  OutgoingMessage pop() {
    OutgoingMessage out = std::move(ring_[first_]);
    ring_[first_] = {};
    first_ = (first_ + 1) % ring_.size();
    --size_;
    return out;
  }
  /// Removes the oldest droppable message, keeping the others in order: false when there is none.
  bool drop_oldest_droppable() {
    std::size_t i = 0;
    while (i < size_ && !at(i).droppable) ++i;
    if (i == size_) return false;
    for (; i + 1 < size_; ++i) at(i) = std::move(at(i + 1));
    at(size_ - 1) = {};
    --size_;
    return true;
  }

 private:
  OutgoingMessage& at(std::size_t i) { return ring_[(first_ + i) % ring_.size()]; }

  std::vector<OutgoingMessage> ring_;
  std::size_t first_ = 0, size_ = 0;
};

}  // namespace bopbop::http
