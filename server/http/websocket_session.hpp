#pragma once
// One WebSocket client of /ws (Beast's chat-multi example, plus a bound): the hello first, then
// whatever the broadcast delivers. One write in flight; a queue of at most limits.queued_messages
// behind it, where a new message pushes out the oldest state frame (a newer frame supersedes
// it) so that a slow client loses frames, never the server's memory nor the others' pace.
#include "broadcast.hpp"
#include "connection_limit.hpp"
#include "transport_limits.hpp"

#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <deque>
#include <memory>
#include <string>

namespace bopbop::http {

class WebSocketSession : public MessageSink, public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(boost::asio::ip::tcp::socket&& socket, Broadcast& broadcast, const TransportLimits& limits,
                   std::shared_ptr<const std::string> hello, ConnectionSlot slot);
  ~WebSocketSession() override;

  void run(const boost::beast::http::request<boost::beast::http::string_body>& upgrade);
  void deliver(const OutgoingMessage& message) override;
  void close() override;

 private:
  void on_accept(boost::beast::error_code ec);
  void do_read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  void on_deliver(const OutgoingMessage& message);
  bool drop_oldest_state();
  void do_write();
  void on_write(boost::beast::error_code ec, std::size_t bytes);
  void leave();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  Broadcast& broadcast_;
  const TransportLimits& limits_;
  std::shared_ptr<const std::string> hello_;
  ConnectionSlot slot_;
  /// On the strand only:
  std::deque<OutgoingMessage> queue_;  // front() is being written while writing_
  bool writing_ = false, joined_ = false, closing_ = false;
};

}  // namespace bopbop::http
