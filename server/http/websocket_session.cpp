#include "websocket_session.hpp"

#include <algorithm>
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

WebSocketSession::WebSocketSession(net::ip::tcp::socket&& socket, Broadcast& broadcast, const TransportLimits& limits,
                                   std::shared_ptr<const std::string> hello, ConnectionSlot slot)
    : ws_(std::move(socket)),
      broadcast_(broadcast),
      limits_(limits),
      hello_(std::move(hello)),
      slot_(std::move(slot)) {}

WebSocketSession::~WebSocketSession() { leave(); }

void WebSocketSession::run(const beast::http::request<beast::http::string_body>& upgrade) {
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
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& response) { response.set(beast::http::field::server, "bopbop"); }));
  ws_.read_message_max(limits_.client_message);
  ws_.async_accept(upgrade, beast::bind_front_handler(&WebSocketSession::on_accept, shared_from_this()));
}

void WebSocketSession::on_accept(beast::error_code ec) {
  if (ec) return fail(ec, "accept");
  // The hello is queued before the session joins, so it is the first message the client gets.
  on_deliver({hello_, false});
  joined_ = true;
  broadcast_.join(this, weak_from_this());
  do_read();
}

// The stream is server to client: what a client sends is read (so that pings, pongs and the
// close handshake are processed) and then discarded.
void WebSocketSession::do_read() {
  ws_.async_read(buffer_, beast::bind_front_handler(&WebSocketSession::on_read, shared_from_this()));
}

void WebSocketSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    leave();
    return fail(ec, "read");
  }
  buffer_.consume(buffer_.size());
  do_read();
}

void WebSocketSession::deliver(const OutgoingMessage& message) {
  net::post(ws_.get_executor(), [self = shared_from_this(), message] { self->on_deliver(message); });
}

void WebSocketSession::on_deliver(const OutgoingMessage& message) {
  if (closing_) return;
  if (queue_.size() >= limits_.queued_messages && !drop_oldest_state()) {
    if (message.droppable) {
      ++broadcast_.counters().frames_dropped;
      return;
    }
    // Only announcements are queued and the client reads none of them: it is too far behind.
    ++broadcast_.counters().clients_evicted;
    return close();
  }
  queue_.push_back(message);
  if (!writing_) do_write();
}

// The oldest state frame waiting (not the one being written): true when one was dropped.
bool WebSocketSession::drop_oldest_state() {
  const auto first = queue_.begin() + (writing_ ? 1 : 0);
  const auto oldest = std::find_if(first, queue_.end(), [](const OutgoingMessage& m) { return m.droppable; });
  if (oldest == queue_.end()) return false;
  queue_.erase(oldest);
  ++broadcast_.counters().frames_dropped;
  return true;
}

void WebSocketSession::do_write() {
  writing_ = true;
  ws_.text(true);
  ws_.async_write(net::buffer(*queue_.front().text),
                  beast::bind_front_handler(&WebSocketSession::on_write, shared_from_this()));
}

void WebSocketSession::on_write(beast::error_code ec, std::size_t) {
  if (ec) {
    leave();
    return fail(ec, "write");
  }
  ++(queue_.front().droppable ? broadcast_.counters().frames_sent : broadcast_.counters().messages_sent);
  queue_.pop_front();
  if (queue_.empty()) {
    writing_ = false;
    return;
  }
  do_write();
}

void WebSocketSession::close() {
  net::post(ws_.get_executor(), [self = shared_from_this()] {
    if (self->closing_) return;
    self->closing_ = true;
    self->leave();
    self->ws_.async_close(websocket::close_code::going_away, [self](beast::error_code ec) { fail(ec, "close"); });
  });
}

void WebSocketSession::leave() {
  if (!joined_) return;
  joined_ = false;
  broadcast_.leave(this);
}

}  // namespace bopbop::http
