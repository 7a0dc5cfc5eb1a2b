#pragma once
// The server's limits, set on purpose (issue 4): each one bounds what a client can make the
// server hold or do, and each has the status a request past it gets.
#include <chrono>
#include <cstddef>

namespace bopbop::server {

struct Limits {
  std::size_t body = 64 * 1024;             // bytes of a request body: 413 beyond
  std::size_t header = 8 * 1024;            // bytes of a request's start line and headers: 431 beyond
  std::chrono::seconds idle{30};            // an HTTP connection waiting for (or sending) a request
  std::chrono::seconds websocket_idle{30};  // a WebSocket client that answers no ping in this time is closed
  int connections = 512;                    // open TCP connections: 503 beyond
  std::size_t queued_messages = 8;          // per WebSocket client; the oldest state frames are dropped beyond
  std::size_t client_message = 4096;        // bytes of a message from a WebSocket client
  int sweeps_running = 2;                   // sweep jobs solving at once: 429 beyond
  std::size_t sweep_points = 200;           // grid points of one sweep: 400 beyond
  std::size_t sweeps_kept = 32;             // finished sweep jobs remembered (the oldest forgotten)
  std::size_t presets = 1000;               // presets on disk: 429 beyond
  int websocket_send_buffer = 128 * 1024;   // bytes of kernel send buffer per WebSocket client (~1 s of frames)
};

}  // namespace bopbop::server
