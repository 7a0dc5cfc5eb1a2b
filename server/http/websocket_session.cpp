#include "websocket_session.hpp"

#include <boost/asio/post.hpp>

#include <array>
#include <iostream>

namespace bopbop::http {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;

namespace {

void fail(const beast::error_code& ec, const char* what) {
  if (ec == net::error::operation_aborted || ec == websocket::error::closed || ec == net::error::eof ||
      ec == net::error::connection_reset || ec == net::error::broken_pipe || ec == net::error::not_connected ||
      ec == beast::error::timeout)
    return;
  std::cerr << "bopbop serve: websocket " << what << ": " << ec.message() << "\n";
}

}  // namespace

WebSocketSession::WebSocketSession(net::ip::tcp::socket&& socket, StreamService& service, const TransportLimits& limits,
                                   ClientHandshake handshake, ConnectionSlot slot)
    : ws_(std::move(socket)),
      service_(service),
      limits_(limits),
      handshake_(std::move(handshake)),
      slot_(std::move(slot)),
      queue_(limits.queued_messages) {}

WebSocketSession::~WebSocketSession() { leave(); }

void WebSocketSession::run(beast::http::request<beast::http::string_body> upgrade) {
  upgrade_ = std::move(upgrade);
  net::post(ws_.get_executor(), [self = shared_from_this()] { self->accept(); });
}

void WebSocketSession::accept() {
  beast::error_code ignored;
  auto& socket = beast::get_lowest_layer(ws_).socket();
  // A small kernel buffer: a stalled client holds about a second of frames there, not megabytes.
  socket.set_option(net::socket_base::send_buffer_size(limits_.websocket_send_buffer), ignored);
  socket.set_option(net::ip::tcp::no_delay(true), ignored);
  // The WebSocket's own timeouts from here on: pings when the client is quiet, closed when it
  // answers none within websocket_idle.
  beast::get_lowest_layer(ws_).expires_never();
  websocket::stream_base::timeout timeout = websocket::stream_base::timeout::suggested(beast::role_type::server);
  timeout.idle_timeout = limits_.websocket_idle;
  timeout.keep_alive_pings = true;
  ws_.set_option(timeout);
  ws_.set_option(websocket::stream_base::decorator([subprotocol = handshake_.subprotocol](websocket::response_type& r) {
    r.set(beast::http::field::server, "bopbop");
    if (!subprotocol.empty()) r.set(beast::http::field::sec_websocket_protocol, subprotocol);
  }));
  ws_.read_message_max(limits_.client_message);
  ws_.async_accept(upgrade_, beast::bind_front_handler(&WebSocketSession::on_accept, shared_from_this()));
}

void WebSocketSession::on_accept(beast::error_code ec) {
  upgrade_ = {};
  if (ec) return fail(ec, "accept");
  joined_ = true;
  service_.open(*this);
  do_read();
}

void WebSocketSession::do_read() {
  ws_.async_read(buffer_,
                 with_memory(memory_, beast::bind_front_handler(&WebSocketSession::on_read, shared_from_this())));
}

// Whatever the client sends goes to the service whole; the read also processes pings, pongs and
// the close handshake.
void WebSocketSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    leave();
    return fail(ec, "read");
  }
  const auto data = buffer_.cdata();
  if (joined_) service_.receive(*this, {static_cast<const char*>(data.data()), data.size()}, ws_.got_binary());
  buffer_.consume(buffer_.size());
  do_read();
}

void WebSocketSession::send(const OutgoingMessage& message) {
  if (closing_ || !joined_) return;
  if (queue_.full()) {
    if (queue_.drop_oldest_droppable()) {
      ++service_.counters().frames_dropped;
    } else if (message.droppable) {
      ++service_.counters().frames_dropped;
      return;
    } else {
      // Only announcements are queued and the client reads none of them: it is too far behind.
      ++service_.counters().clients_evicted;
      return close();
    }
  }
  queue_.push(message);
  if (!writing_) do_write();
}

void WebSocketSession::do_write() {
  writing_ = true;
  in_flight_ = queue_.pop();
  ws_.binary(in_flight_.binary);
  const std::array<net::const_buffer, 2> buffers{net::buffer(in_flight_.prefix.data(), in_flight_.prefix_size),
                                                 net::buffer(*in_flight_.text)};
  ws_.async_write(buffers,
                  with_memory(memory_, beast::bind_front_handler(&WebSocketSession::on_write, shared_from_this())));
}

void WebSocketSession::on_write(beast::error_code ec, std::size_t) {
  if (ec) {
    writing_ = false;
    in_flight_ = {};
    leave();
    return fail(ec, "write");
  }
  ++(in_flight_.droppable ? service_.counters().frames_sent : service_.counters().messages_sent);
  in_flight_ = {};
  if (queue_.empty() || closing_) {
    writing_ = false;
    return;
  }
  do_write();
}

// Deferred: a service may close a client while it walks its clients, and leave() changes them.
void WebSocketSession::close() {
  if (closing_) return;
  closing_ = true;
  net::post(ws_.get_executor(), [self = shared_from_this()] {
    self->leave();
    self->ws_.async_close(websocket::close_code::going_away, [self](beast::error_code ec) { fail(ec, "close"); });
  });
}

void WebSocketSession::leave() {
  if (!joined_) return;
  joined_ = false;
  service_.leave(*this);
}

}  // namespace bopbop::http
