#pragma once
// The transport's limits, set on purpose: each bounds what a client can make the server hold or
// do, and each has the status a request past it gets (docs/api.md, "Limits"). The cap on open
// connections is ConnectionLimit's (connection_limit.hpp).
#include <chrono>
#include <cstddef>

namespace bopbop::http {

struct TransportLimits {
  std::size_t body = 64 * 1024;   // bytes of a request body: 413 beyond
  std::size_t header = 8 * 1024;  // bytes of a request's start line and headers: 431 beyond
  /// An HTTP connection waiting for a request, or sending one (its header and body together: a
  /// client trickling bytes is cut at this time, slowloris or not), or not reading an answer.
  std::chrono::seconds idle{30};
  std::chrono::seconds websocket_idle{30};  // a WebSocket client that answers no ping in this time is closed
  /// Per WebSocket client: 0.53 s of frames at 60 Hz; beyond, the oldest state frames are dropped.
  std::size_t queued_messages = 32;
  std::size_t client_message = 4096;       // bytes of a message from a WebSocket client
  int websocket_send_buffer = 128 * 1024;  // bytes of kernel send buffer per WebSocket client (~1 s of frames)
};

}  // namespace bopbop::http
