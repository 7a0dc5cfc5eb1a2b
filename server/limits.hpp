#pragma once
// The server's limits, set on purpose (issue 4): each one bounds what a client can make the
// server hold or do, and each has the status a request past it gets.
#include <chrono>
#include <cstddef>

namespace bopbop::server {

struct Limits {
  std::size_t body = 64 * 1024;             // bytes of a request body: 413 beyond
  std::size_t header = 8 * 1024;            // bytes of a request's start line and headers: 431 beyond
  // An HTTP connection waiting for a request, or sending one (its header and body together: a
  // client trickling bytes is cut at this time, slowloris or not), or not reading an answer.
  std::chrono::seconds idle{30};
  std::chrono::seconds websocket_idle{30};  // a WebSocket client that answers no ping in this time is closed
  int connections = 512;                    // open TCP connections: 503 beyond
  std::size_t queued_messages = 32;         // per WebSocket client (0.53 s of frames); the oldest state frames are dropped beyond
  std::size_t client_message = 4096;        // bytes of a message from a WebSocket client
  int solves_waiting = 8;                   // solves (PUT /api/gait, POST /api/solve) running or queued: 429 beyond
  int sweeps_running = 2;                   // sweep jobs solving at once: 429 beyond
  std::size_t sweep_points = 200;           // grid points of one sweep: 400 beyond
  std::size_t sweeps_kept = 32;             // finished sweep jobs remembered (the oldest forgotten)
  std::size_t presets = 1000;               // presets on disk: 429 beyond
  int websocket_send_buffer = 128 * 1024;   // bytes of kernel send buffer per WebSocket client (~1 s of frames)
};

}  // namespace bopbop::server
