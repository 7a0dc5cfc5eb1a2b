#pragma once
// The REST API's limits, set on purpose: each bounds the work or the storage a client can make
// the server take on, and each has the status a request past it gets (docs/api.md, "Limits").
#include <cstddef>
#include <cstdint>

namespace bopbop::api {

struct ApiLimits {
  int solves_waiting = 8;          // solves (PUT /api/gait, POST /api/solve) running or queued: 429 beyond
  int sweeps_running = 2;          // sweep jobs solving at once: 429 beyond
  std::size_t sweep_points = 200;  // grid points of one sweep: 400 beyond
  std::size_t sweeps_kept = 32;    // finished sweep jobs remembered (the oldest forgotten)
  std::size_t presets = 1000;      // presets on disk: 429 beyond
  std::size_t recordings = 32;     // recordings on disk: 429 beyond
  std::uintmax_t recording_bytes = std::uintmax_t{1} << 30;  // bytes of recordings on disk (1 GiB): 429 beyond
  int optimizations_running = 2;                             // searches for the cheapest gait at once: 429 beyond
  std::size_t optimizations_kept = 32;                       // finished searches remembered (the oldest forgotten)
  int optimization_evaluations = 2000;  // solves of one search at most (max_evaluations): 400 beyond
};

}  // namespace bopbop::api
