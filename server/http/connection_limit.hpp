#pragma once
// The cap on open connections: the listener takes a slot per accepted socket and the session
// holding it (HTTP, then WebSocket after an upgrade) gives it back when it ends.
#include <atomic>
#include <memory>
#include <optional>

namespace bopbop::http {

class ConnectionSlot {
 public:
  explicit ConnectionSlot(std::shared_ptr<std::atomic<int>> open) : open_(std::move(open)) {}
  ConnectionSlot(ConnectionSlot&&) = default;
  ConnectionSlot& operator=(ConnectionSlot&&) = default;
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;
  ~ConnectionSlot() {
    if (open_) --*open_;
  }

 private:
  /// Shared so that a slot outliving the listener (a session ending late) still counts down safely.
  std::shared_ptr<std::atomic<int>> open_;
};

class ConnectionLimit {
 public:
  explicit ConnectionLimit(int max) : max_(max) {}
  std::optional<ConnectionSlot> try_acquire() {
    if (++*open_ > max_) {
      --*open_;
      return std::nullopt;
    }
    return ConnectionSlot(open_);
  }
  int open() const { return open_->load(); }
  int max() const { return max_; }

 private:
  int max_;
  std::shared_ptr<std::atomic<int>> open_ = std::make_shared<std::atomic<int>>(0);
};

}  // namespace bopbop::http
