#pragma once
// One HTTP connection (Beast's advanced_server): reads a request within the header and body
// limits, hands it to the Router, writes the answer, and again while the client keeps it
// alive; an Upgrade to /ws becomes a WebSocketSession. One request at a time: the next is
// read only once the answer is written, so a client cannot queue work on the server.
#include "access_control.hpp"
#include "broadcast.hpp"
#include "connection_limit.hpp"
#include "limits.hpp"
#include "routes.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <chrono>
#include <memory>
#include <optional>
#include <string>

namespace bopbop::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

// What every session shares, owned by `bopbop serve`.
struct SessionShared {
  const Router& router;
  Broadcast& broadcast;
  const Limits& limits;
  const AccessPolicy& access;
  std::shared_ptr<const std::string> hello;  // the first WebSocket message
};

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
  void answer(ApiResponse response);
  void on_write(bool close, beast::error_code ec, std::size_t bytes);
  void do_close();
  void do_drain();

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  SessionShared& shared_;
  ConnectionSlot slot_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<http::response<http::string_body>> response_;  // the one being written
  // The request being answered, for the access log and the answer's framing.
  std::string method_, target_;
  unsigned version_ = 11;
  bool keep_alive_ = false, close_after_ = false;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace bopbop::server
