#include "listener.hpp"

#include "access_log.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

namespace bopbop::http {

Listener::Listener(net::io_context& ioc, const tcp::endpoint& endpoint, SessionShared& shared,
                   ConnectionLimit& connections)
    : ioc_(ioc), acceptor_(net::make_strand(ioc)), shared_(shared), connections_(connections) {
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(net::socket_base::reuse_address(true));  // a restart rebinds at once
  acceptor_.bind(endpoint);
  acceptor_.listen(net::socket_base::max_listen_connections);
}

void Listener::run() { do_accept(); }

void Listener::stop() {
  net::post(acceptor_.get_executor(), [self = shared_from_this()] {
    beast::error_code ignored;
    self->acceptor_.close(ignored);
  });
}

void Listener::do_accept() {
  acceptor_.async_accept(net::make_strand(ioc_), beast::bind_front_handler(&Listener::on_accept, shared_from_this()));
}

void Listener::on_accept(beast::error_code ec, tcp::socket socket) {
  if (ec == net::error::operation_aborted || !acceptor_.is_open()) return;  // stopped
  if (ec) {
    // Out of descriptors and the like: this connection is lost, the next may be fine.
    std::cerr << "bopbop serve: accept: " << ec.message() << "\n";
    return do_accept();
  }
  beast::error_code ignored;
  socket.set_option(tcp::no_delay(true), ignored);  // small answers go out now, not after a delayed ACK
  if (auto slot = connections_.try_acquire())
    std::make_shared<HttpSession>(std::move(socket), shared_, std::move(*slot))->run();
  else
    refuse(std::move(socket));
  do_accept();
}

// 503 without reading the request: the point is to spend as little as possible on it.
void Listener::refuse(tcp::socket socket) {
  static const std::string kResponse = [] {
    const std::string body = nlohmann::json{{"error",
                                             {{"code", "too_many_connections"},
                                              {"message", "the server holds its maximum of connections; retry later"}}}}
                                 .dump();
    return "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\nRetry-After: 1\r\nConnection: "
           "close\r\n"
           "Content-Length: " +
           std::to_string(body.size()) + "\r\n\r\n" + body;
  }();
  log_request("-", "-", 503, {}, kResponse.size());
  auto refused = std::make_shared<Refused>(std::move(socket));
  refused->stream.expires_after(std::chrono::seconds(2));
  net::async_write(refused->stream, net::buffer(kResponse), [refused](beast::error_code ec, std::size_t) {
    if (ec) return;
    refused->stream.socket().shutdown(tcp::socket::shutdown_send, ec);
    drain(refused);
  });
}

// Reads what the client sent until it closes (or 2 s pass): closing a socket with unread data
// would reset the connection and could lose the 503 before the client reads it.
void Listener::drain(const std::shared_ptr<Refused>& refused) {
  refused->stream.async_read_some(net::buffer(refused->sink), [refused](beast::error_code ec, std::size_t) {
    if (!ec) drain(refused);
  });
}

}  // namespace bopbop::http
