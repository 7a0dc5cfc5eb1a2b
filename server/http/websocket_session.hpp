#pragma once
// One WebSocket client of a stream endpoint (Beast's chat-multi example, plus a bound), on the
// streams' thread (stream_loop.hpp): the service greets it, hears what it sends, and queues what
// it is sent. One write in flight; a queue of at most limits.queued_messages behind it, where a
// new message pushes out the oldest droppable one (a newer frame supersedes it) so that a slow
// client loses frames, never the server's memory nor the others' pace. Writing a frame allocates
// nothing: the queue is a fixed ring and the operations run in the session's own memory.
#include "connection_limit.hpp"
#include "handler_memory.hpp"
#include "message_queue.hpp"
#include "stream_loop.hpp"
#include "stream_service.hpp"
#include "transport_limits.hpp"

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <memory>
#include <string>

namespace bopbop::http {

class WebSocketSession : public StreamClient, public std::enable_shared_from_this<WebSocketSession> {
 public:
  /// `socket` belongs to the streams' io_context; nothing runs before run().
  WebSocketSession(boost::asio::ip::tcp::socket&& socket, StreamService& service, const TransportLimits& limits,
                   ClientHandshake handshake, ConnectionSlot slot);
  ~WebSocketSession() override;

  /// Answers the upgrade (with the chosen subprotocol, if any), then serves; from any thread.
  void run(boost::beast::http::request<boost::beast::http::string_body> upgrade);

  void send(const OutgoingMessage& message) override;
  void close() override;
  const ClientHandshake& handshake() const override { return handshake_; }

 private:
  void accept();
  void on_accept(boost::beast::error_code ec);
  void do_read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  void do_write();
  void on_write(boost::beast::error_code ec, std::size_t bytes);
  void leave();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  StreamService& service_;
  const TransportLimits& limits_;
  ClientHandshake handshake_;
  ConnectionSlot slot_;
  boost::beast::http::request<boost::beast::http::string_body> upgrade_;
  HandlerMemory memory_;
  MessageQueue queue_;
  OutgoingMessage in_flight_;  // the message being written while writing_
  bool writing_ = false, joined_ = false, closing_ = false;
};

}  // namespace bopbop::http
