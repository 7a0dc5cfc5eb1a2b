#pragma once
// Memory for a session's asynchronous operations, so that writing a frame allocates nothing: a
// few fixed blocks owned by the session, handed to Asio through the handler's associated
// allocator (Asio allocates every operation, and the operations a composed one starts, with it).
// A request that does not fit, or finds every block taken, falls back to the heap. One thread
// only (the streams' thread, stream_loop.hpp).
#include <boost/asio/associated_allocator.hpp>

#include <array>
#include <cstddef>
#include <new>
#include <utility>

namespace bopbop::http {

class HandlerMemory {
 public:
  HandlerMemory() = default;
  HandlerMemory(const HandlerMemory&) = delete;
  HandlerMemory& operator=(const HandlerMemory&) = delete;

  void* allocate(std::size_t size) {
    if (size <= kBlockSize)
      for (Block& block : blocks_)
        if (!block.used) {
          block.used = true;
          return block.bytes;
        }
    return ::operator new(size);
  }
  void deallocate(void* pointer) {
    for (Block& block : blocks_)
      if (pointer == block.bytes) {
        block.used = false;
        return;
      }
    ::operator delete(pointer);
  }

 private:
  static constexpr std::size_t kBlockSize = 1024;  // bytes; Beast's websocket write holds three operations
  struct Block {
    alignas(std::max_align_t) unsigned char bytes[kBlockSize];
    bool used = false;
  };
  std::array<Block, 6> blocks_{};  // a read and a write in flight, each with its inner operations
};

/// The standard allocator interface over a HandlerMemory.
template <class T>
class HandlerAllocator {
 public:
  using value_type = T;
  explicit HandlerAllocator(HandlerMemory& memory) : memory_(&memory) {}
  template <class U>
  HandlerAllocator(const HandlerAllocator<U>& other) noexcept : memory_(other.memory_) {}  // NOLINT: rebinding
  T* allocate(std::size_t n) { return static_cast<T*>(memory_->allocate(sizeof(T) * n)); }
  void deallocate(T* pointer, std::size_t) { memory_->deallocate(pointer); }
  template <class U>
  bool operator==(const HandlerAllocator<U>& other) const noexcept {
    return memory_ == other.memory_;
  }
  template <class U>
  bool operator!=(const HandlerAllocator<U>& other) const noexcept {
    return memory_ != other.memory_;
  }

 private:
  template <class>
  friend class HandlerAllocator;
  HandlerMemory* memory_;
};

/// `handler` with `memory` as its associated allocator; its executor stays the handler's own.
template <class Handler>
class WithMemory {
 public:
  using allocator_type = HandlerAllocator<void>;
  WithMemory(HandlerMemory& memory, Handler handler) : memory_(memory), handler_(std::move(handler)) {}
  allocator_type get_allocator() const noexcept { return allocator_type(memory_); }
  template <class... Args>
  void operator()(Args&&... args) {
    handler_(std::forward<Args>(args)...);
  }

 private:
  HandlerMemory& memory_;
  Handler handler_;
};

template <class Handler>
WithMemory<Handler> with_memory(HandlerMemory& memory, Handler handler) {
  return WithMemory<Handler>(memory, std::move(handler));
}

}  // namespace bopbop::http
