#pragma once
// One HTTP connection (Beast's advanced_server): reads a request within the header and body
// limits, hands it to the Site, writes the answer, and again while the client keeps it alive; an
// Upgrade to a stream's path becomes a WebSocketSession of that stream, on the streams' thread.
// One request at a time: the next is read only once the answer is written, so a client cannot
// queue work on the server.
#include "access_control.hpp"
#include "connection_limit.hpp"
#include "site.hpp"
#include "stream_loop.hpp"
#include "stream_service.hpp"
#include "transport_limits.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace bopbop::http {

namespace beast = boost::beast;
namespace beast_http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

/// A WebSocket endpoint: its path, the subprotocols it speaks (Sec-WebSocket-Protocol; none: it
/// selects none, whatever the client offers), and the service its clients talk to.
struct StreamEndpoint {
  std::string path;
  std::vector<std::string> subprotocols;
  StreamService& service;
};

/// What every session shares, owned by `bopbop serve`.
struct SessionShared {
  const Site& site;
  std::vector<StreamEndpoint> streams;
  const TransportLimits& limits;
  const AccessPolicy& access;
  StreamLoop& stream_loop;  // where the WebSocket sessions run
};

/// The first subprotocol of `offered` (the Sec-WebSocket-Protocol header's comma-separated list,
/// in the client's order of preference) that `spoken` has; "" when none.
std::string chosen_subprotocol(const std::string& offered, const std::vector<std::string>& spoken);

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, SessionShared& shared, ConnectionSlot slot);
  void run();

 private:
  void do_read();
  void on_header(beast::error_code ec, std::size_t bytes);
  void do_read_body();
  void on_read(beast::error_code ec, std::size_t bytes);
  void refuse(beast::error_code ec);
  void handle();
  void upgrade();
  void refuse_upgrade(const ApiError& error);
  void start_stream(const StreamEndpoint& endpoint, std::string subprotocol);
  void answer(ApiResponse response);
  void on_write(bool close, beast::error_code ec, std::size_t bytes);
  void do_close();
  void do_drain();

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  SessionShared& shared_;
  ConnectionSlot slot_;
  std::optional<beast_http::request_parser<beast_http::string_body>> parser_;
  std::optional<beast_http::response<beast_http::string_body>> response_;  // the one being written
  /// The request being answered, for the access log and the answer's framing.
  std::string method_, target_;
  unsigned long id_ = 0;
  unsigned version_ = 11;
  bool keep_alive_ = false, close_after_ = false;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace bopbop::http
