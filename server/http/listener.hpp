#pragma once
// Accepts connections on the server's port (Beast's advanced_server): each on a strand of its
// own, as an HttpSession holding a connection slot; past the connection cap, a 503 and close.
#include "http_session.hpp"

#include <boost/asio/strand.hpp>

#include <array>
#include <memory>

namespace bopbop::http {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  /// Binds and listens at once (boost::system::system_error when the address is taken).
  Listener(net::io_context& ioc, const tcp::endpoint& endpoint, SessionShared& shared, ConnectionLimit& connections);
  tcp::endpoint local_endpoint() const { return acceptor_.local_endpoint(); }
  void run();
  void stop();  // no more connections; the open ones are the sessions' to end

 private:
  void do_accept();
  void on_accept(beast::error_code ec, tcp::socket socket);
  /// A connection past the cap, kept only until the client has read its 503.
  struct Refused {
    explicit Refused(tcp::socket&& socket) : stream(std::move(socket)) {}
    beast::tcp_stream stream;
    std::array<char, 512> sink{};
  };
  static void refuse(tcp::socket socket);
  static void drain(const std::shared_ptr<Refused>& refused);

  net::io_context& ioc_;
  tcp::acceptor acceptor_;
  SessionShared& shared_;
  ConnectionLimit& connections_;
};

}  // namespace bopbop::http
