#pragma once
// One line per request on stderr: time (UTC), method, target (a token= in its query hidden),
// status, duration, bytes sent.
#include <chrono>
#include <cstddef>
#include <string_view>

namespace bopbop::http {

void log_request(std::string_view method, std::string_view target, int status,
                 std::chrono::steady_clock::duration duration, std::size_t bytes);

}  // namespace bopbop::http
