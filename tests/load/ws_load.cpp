// WebSocket load on a running `bopbop serve`: N clients on /ws at once, each reading every
// frame; reports the interval between state frames as the clients see them (p50, p99, max),
// the frames each client got per second, and the server's CPU over the same window (from
// /api/stats: the load client's own CPU is not counted). Each client also checks that the
// state frames' `index` goes up by exactly one from the first frame it got on: `frames_lost`
// counts the indices skipped (frames the server dropped for it), `sequence_errors` the frames
// whose index was not the previous one plus one.
//
//   ws_load [--url http://127.0.0.1:8080] [--clients 200] [--seconds 20] [--foxglove]
//
// With --foxglove the clients speak the Foxglove WebSocket protocol at /foxglove instead: each
// subscribes to every advertised channel (ids 1 to 7, docs/foxglove.md) and the frames timed are
// the /tf messages; a gap of more than one display period in their timestamps counts as lost.
//
// Plain sockets and epoll, no JSON parsing of frames (the index is read from its fixed place at
// the start): only their arrival times and order matter, and a client that spends its time
// parsing would measure itself rather than the server.
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  std::string host = "127.0.0.1";
  int port = 8080;
  int clients = 200;
  double seconds = 20.0;
  bool foxglove = false;
};

constexpr int kFoxgloveChannels = 7;           // /robot_description ... /bopbop/events
constexpr std::uint32_t kFoxgloveTf = 2;       // /tf's channel id, subscribed under the same id
constexpr double kDisplayPeriodNs = 1e9 / 60;  // the Director's display rate

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--foxglove") {
      o.foxglove = true;
      --i;
      continue;
    }
    if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
    const std::string value = argv[i + 1];
    if (flag == "--clients")
      o.clients = std::stoi(value);
    else if (flag == "--seconds")
      o.seconds = std::stod(value);
    else if (flag == "--url") {
      const std::string rest = value.substr(value.find("//") + 2);
      o.host = rest.substr(0, rest.find(':'));
      o.port = std::stoi(rest.substr(rest.find(':') + 1));
    } else {
      throw std::invalid_argument("unknown flag " + flag + " (--url, --clients, --seconds, --foxglove)");
    }
  }
  return o;
}

int connect_to(const Options& o) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(o.port));
  inet_pton(AF_INET, o.host.c_str(), &address.sin_addr);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0)
    throw std::runtime_error(std::string("connect: ") + std::strerror(errno));
  return fd;
}

void send_all(int fd, const std::string& text) {
  for (std::size_t sent = 0; sent < text.size();) {
    const ssize_t n = ::send(fd, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) throw std::runtime_error("send failed");
    sent += static_cast<std::size_t>(n);
  }
}

// Blocking until the end of the headers; returns the headers and leaves what followed in `rest`.
std::string read_head(int fd, std::string& rest) {
  std::string data;
  char chunk[4096];
  while (data.find("\r\n\r\n") == std::string::npos) {
    const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
    if (n <= 0) throw std::runtime_error("closed before the end of the headers");
    data.append(chunk, static_cast<std::size_t>(n));
  }
  const std::size_t end = data.find("\r\n\r\n") + 4;
  rest = data.substr(end);
  return data.substr(0, end);
}

nlohmann::json get_stats(const Options& o) {
  const int fd = connect_to(o);
  send_all(fd, "GET /api/stats HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  std::string body;
  read_head(fd, body);
  char chunk[4096];
  for (ssize_t n; (n = ::recv(fd, chunk, sizeof chunk, 0)) > 0;) body.append(chunk, static_cast<std::size_t>(n));
  ::close(fd);
  return nlohmann::json::parse(body);
}

// A client's text message, masked with a zero mask (which leaves the payload as it is).
std::string client_text(const std::string& payload) {
  std::string frame = {static_cast<char>(0x81),
                       static_cast<char>(0x80 | 126),
                       static_cast<char>(payload.size() >> 8),
                       static_cast<char>(payload.size() & 0xff),
                       0,
                       0,
                       0,
                       0};
  return frame + payload;
}

class Client {
 public:
  Client(const Options& o) : fd_(connect_to(o)), foxglove_(o.foxglove) {
    send_all(fd_, std::string(foxglove_ ? "GET /foxglove" : "GET /ws") + " HTTP/1.1\r\nHost: " + o.host +
                      "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n" +
                      (foxglove_ ? "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n" : "") +
                      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n");
    const std::string head = read_head(fd_, buffer_);
    if (head.rfind("HTTP/1.1 101", 0) != 0) throw std::runtime_error("no upgrade: " + head.substr(0, head.find('\r')));
    if (!foxglove_) return;
    nlohmann::json subscriptions = nlohmann::json::array();
    for (int id = 1; id <= kFoxgloveChannels; ++id) subscriptions.push_back({{"id", id}, {"channelId", id}});
    send_all(fd_, client_text(nlohmann::json{{"op", "subscribe"}, {"subscriptions", subscriptions}}.dump()));
  }
  int fd() const { return fd_; }
  std::vector<Clock::time_point>& arrivals() { return arrivals_; }
  long frames_lost() const { return frames_lost_; }
  long sequence_errors() const { return sequence_errors_; }

  // Everything readable now; false when the server closed the connection.
  bool read(Clock::time_point now) {
    char chunk[65536];
    for (;;) {
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, MSG_DONTWAIT);
      if (n == 0) return false;
      if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK;
      buffer_.append(chunk, static_cast<std::size_t>(n));
      cut_frames(now);
    }
  }

 private:
  void cut_frames(Clock::time_point now) {
    // frame_json.cpp writes the index first, right after the type.
    static const std::string kState = "{\"type\":\"state\",\"index\":";
    std::size_t start = 0;
    for (;;) {
      const std::size_t available = buffer_.size() - start;
      if (available < 2) break;
      const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(buffer_[start + i]); };
      const int opcode = byte(0) & 0x0F;
      std::size_t length = byte(1) & 0x7F, header = 2;
      if (length == 126) {
        if (available < 4) break;
        length = (std::size_t{byte(2)} << 8) | byte(3);
        header = 4;
      } else if (length == 127) {
        if (available < 10) break;
        length = 0;
        for (std::size_t i = 2; i < 10; ++i) length = (length << 8) | byte(i);
        header = 10;
      }
      if (available < header + length) break;
      const std::size_t payload = start + header;
      if (!foxglove_ && opcode == 0x1 && buffer_.compare(payload, kState.size(), kState) == 0) {
        arrivals_.push_back(now);
        // The whole frame is in the buffer, and its digits end at the next ','.
        check_sequence(std::strtol(buffer_.data() + payload + kState.size(), nullptr, 10));
      }
      if (foxglove_ && opcode == 0x2 && length >= 13 && byte(header) == 1 &&
          little_endian(payload + 1, 4) == kFoxgloveTf) {
        arrivals_.push_back(now);
        check_time(little_endian(payload + 5, 8));
      }
      if (opcode == 0x9) pong(buffer_.substr(payload, length));
      start = payload + length;
    }
    buffer_.erase(0, start);
  }

  std::uint64_t little_endian(std::size_t at, int bytes) const {
    std::uint64_t value = 0;
    for (int i = bytes - 1; i >= 0; --i) value = (value << 8) | static_cast<unsigned char>(buffer_[at + i]);
    return value;
  }

  // Message data timestamps (ns of simulated time) one display period apart: more is frames lost.
  void check_time(std::uint64_t ns) {
    if (last_time_ > 0 && ns > last_time_) {
      const long periods = std::lround(static_cast<double>(ns - last_time_) / kDisplayPeriodNs);
      if (periods > 1) {
        ++sequence_errors_;
        frames_lost_ += periods - 1;
      }
    }
    last_time_ = ns;
  }

  void check_sequence(long index) {
    if (last_index_ >= 0 && index != last_index_ + 1) {
      ++sequence_errors_;
      frames_lost_ += std::max(0L, index - last_index_ - 1);
    }
    last_index_ = index;
  }

  // A client must mask what it sends; a zero mask leaves the payload as it is.
  void pong(const std::string& payload) {
    std::string frame = {static_cast<char>(0x8A), static_cast<char>(0x80 | payload.size()), 0, 0, 0, 0};
    send_all(fd_, frame + payload);
  }

  int fd_;
  bool foxglove_;
  std::uint64_t last_time_ = 0;
  std::string buffer_;
  std::vector<Clock::time_point> arrivals_;
  long last_index_ = -1;
  long frames_lost_ = 0, sequence_errors_ = 0;
};

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, static_cast<std::size_t>(p / 100.0 * static_cast<double>(values.size())))];
}

void pump(std::vector<Client>& clients, int epoll, Clock::time_point until) {
  epoll_event events[256];
  while (Clock::now() < until) {
    const int n = epoll_wait(epoll, events, 256, 100);
    const auto now = Clock::now();
    for (int i = 0; i < n; ++i)
      if (!clients[events[i].data.u32].read(now)) throw std::runtime_error("a client was disconnected");
  }
}

double module_cpu(const nlohmann::json& stats) {
  double total = 0.0;
  for (const char* m : {"drawer", "motion", "world"})
    total += stats["director"]["modules"][m]["cpu_seconds"].get<double>();
  return total;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::vector<Client> clients;
    clients.reserve(static_cast<std::size_t>(o.clients));
    for (int i = 0; i < o.clients; ++i) clients.emplace_back(o);
    const int epoll = epoll_create1(0);
    for (std::size_t i = 0; i < clients.size(); ++i) {
      epoll_event event{};
      event.events = EPOLLIN;
      event.data.u32 = static_cast<std::uint32_t>(i);
      epoll_ctl(epoll, EPOLL_CTL_ADD, clients[i].fd(), &event);
    }
    pump(clients, epoll, Clock::now() + std::chrono::seconds(2));  // warm-up: hellos read, queues drained
    for (Client& c : clients) c.arrivals().clear();
    const nlohmann::json before = get_stats(o);
    const auto start = Clock::now();
    pump(clients, epoll, start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds)));
    const nlohmann::json after = get_stats(o);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();

    std::vector<double> intervals, rates;
    long frames_lost = 0, sequence_errors = 0, clients_losing = 0;
    for (Client& c : clients) {
      frames_lost += c.frames_lost();
      sequence_errors += c.sequence_errors();
      clients_losing += c.sequence_errors() > 0 ? 1 : 0;
      const auto& a = c.arrivals();
      for (std::size_t i = 1; i < a.size(); ++i)
        intervals.push_back(std::chrono::duration<double, std::milli>(a[i] - a[i - 1]).count());
      rates.push_back(static_cast<double>(a.size()) / elapsed);
    }
    const auto delta = [&](const char* group, const char* key) {
      return after[group][key].get<double>() - before[group][key].get<double>();
    };
    const nlohmann::json result = {
        {"clients", o.clients},
        {"seconds", elapsed},
        {"frames_per_client_per_s",
         {{"min", *std::min_element(rates.begin(), rates.end())},
          {"mean", std::accumulate(rates.begin(), rates.end(), 0.0) / static_cast<double>(rates.size())},
          {"max", *std::max_element(rates.begin(), rates.end())}}},
        {"frame_interval_ms",
         {{"p50", percentile(intervals, 50)},
          {"p99", percentile(intervals, 99)},
          {"max", *std::max_element(intervals.begin(), intervals.end())}}},
        {"server_cpu_cores", delta("server", "cpu_seconds") / elapsed},
        {"director_modules_cpu_cores", (module_cpu(after) - module_cpu(before)) / elapsed},
        {"frames_dropped", o.foxglove ? after["server"]["foxglove"]["frames_dropped"].get<double>() -
                                            before["server"]["foxglove"]["frames_dropped"].get<double>()
                                      : delta("server", "frames_dropped")},
        {"frames_lost", frames_lost},
        {"sequence_errors", sequence_errors},
        {"clients_losing_frames", clients_losing},
        {"overruns", delta("director", "overruns")}};
    std::cout << result.dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ws_load: " << e.what() << "\n";
    return 1;
  }
}
