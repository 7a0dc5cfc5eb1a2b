#include "access_log.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <string>

namespace bopbop::http {

namespace {

// The target with the value of a token= query parameter (a WebSocket client's credential,
// access_control.hpp) replaced: the log must not hold the secret.
std::string without_token(std::string_view target) {
  std::string out(target);
  const std::size_t query = out.find('?');
  for (std::size_t at = query; at != std::string::npos && at < out.size(); at = out.find('&', at + 1)) {
    if (out.compare(at + 1, 6, "token=") != 0) continue;
    const std::size_t value = at + 7, end = std::min(out.find('&', value), out.size());
    out.replace(value, end - value, "(hidden)");
  }
  return out;
}

}  // namespace

void log_request(std::string_view method, std::string_view raw_target, int status,
                 std::chrono::steady_clock::duration duration, std::size_t bytes) {
  const std::string target = without_token(raw_target);
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto millis = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &utc);
  const double ms = std::chrono::duration<double, std::milli>(duration).count();
  // Targets are clipped so that one line stays one line of bounded length.
  const int target_width = static_cast<int>(target.size() < 200 ? target.size() : 200);
  char line[400];
  const int n =
      std::snprintf(line, sizeof line, "%s.%03dZ %.*s %.*s %d %.3fms %zuB\n", stamp, static_cast<int>(millis),
                    static_cast<int>(method.size()), method.data(), target_width, target.c_str(), status, ms, bytes);
  // One fwrite of the whole line: lines from several I/O threads never interleave.
  if (n > 0)
    std::fwrite(line, 1, static_cast<std::size_t>(n < static_cast<int>(sizeof line) ? n : sizeof line - 1), stderr);
}

}  // namespace bopbop::http
