#include "access_log.hpp"

#include <cstdio>
#include <ctime>

namespace bopbop::http {

void log_request(std::string_view method, std::string_view target, int status,
                 std::chrono::steady_clock::duration duration, std::size_t bytes) {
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
                    static_cast<int>(method.size()), method.data(), target_width, target.data(), status, ms, bytes);
  // One fwrite of the whole line: lines from several I/O threads never interleave.
  if (n > 0)
    std::fwrite(line, 1, static_cast<std::size_t>(n < static_cast<int>(sizeof line) ? n : sizeof line - 1), stderr);
}

}  // namespace bopbop::http
