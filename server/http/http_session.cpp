#include "http_session.hpp"

#include "access_log.hpp"
#include "websocket_session.hpp"

#include <boost/beast/websocket/rfc6455.hpp>
#include <boost/range/iterator_range.hpp>

#include <algorithm>
#include <iostream>

namespace bopbop::http {

namespace {

using Clock = std::chrono::steady_clock;

constexpr auto kLinger = std::chrono::seconds(2);  // a closing connection's wait for the client to leave

// A read that ended without a request to answer: the peer left or went quiet.
bool is_quiet_end(const beast::error_code& ec) {
  return ec == beast_http::error::end_of_stream || ec == beast::error::timeout || ec == net::error::operation_aborted ||
         ec == net::error::connection_reset || ec == net::error::eof;
}

void fail(const beast::error_code& ec, const char* what) {
  if (ec == net::error::operation_aborted || ec == net::error::connection_reset || ec == net::error::broken_pipe)
    return;
  std::cerr << "bopbop serve: http " << what << ": " << ec.message() << "\n";
}

ApiRequest to_api_request(beast_http::request<beast_http::string_body>&& request) {
  ApiRequest api;
  api.method = std::string(request.method_string());
  const std::string target(request.target());
  const std::size_t question = target.find('?');
  api.path = target.substr(0, question);
  if (question != std::string::npos) api.query = target.substr(question + 1);
  api.content_type = std::string(request[beast_http::field::content_type]);
  api.accept = std::string(request[beast_http::field::accept]);
  api.if_none_match = std::string(request[beast_http::field::if_none_match]);
  api.accept_encoding = std::string(request[beast_http::field::accept_encoding]);
  api.authorization = std::string(request[beast_http::field::authorization]);
  api.origin = std::string(request[beast_http::field::origin]);
  api.body = std::move(request.body());
  return api;
}

}  // namespace

HttpSession::HttpSession(tcp::socket&& socket, SessionShared& shared, ConnectionSlot slot)
    : stream_(std::move(socket)),
      buffer_(shared.limits.header + shared.limits.body),
      shared_(shared),
      slot_(std::move(slot)) {}

void HttpSession::run() {
  // Onto the session's strand before the first operation (the socket came from the acceptor).
  net::dispatch(stream_.get_executor(), beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
}

void HttpSession::do_read() {
  parser_.emplace();
  parser_->header_limit(static_cast<std::uint32_t>(shared_.limits.header));
  parser_->body_limit(shared_.limits.body);
  stream_.expires_after(shared_.limits.idle);
  beast_http::async_read_header(stream_, buffer_, *parser_,
                                beast::bind_front_handler(&HttpSession::on_header, shared_from_this()));
}

// The header is in: a client waiting on "Expect: 100-continue" (curl with a body past 1 KiB) is
// told to go on, or told at once why its body will not be taken.
void HttpSession::on_header(beast::error_code ec, std::size_t) {
  started_ = Clock::now();
  const auto& request = parser_->get();
  if (parser_->is_header_done()) {
    method_ = std::string(request.method_string());
    target_ = std::string(request.target());
    id_ = shared_.site.next_request_id();
  }
  if (ec) return refuse(ec);
  if (beast::iequals(request[beast_http::field::expect], "100-continue") && !parser_->is_done()) {
    static const std::string kContinue = "HTTP/1.1 100 Continue\r\n\r\n";
    return net::async_write(stream_, net::buffer(kContinue),
                            [self = shared_from_this()](beast::error_code write_ec, std::size_t) {
                              if (write_ec) return fail(write_ec, "write");
                              self->do_read_body();
                            });
  }
  if (parser_->is_done()) return on_read({}, 0);  // no body: skip a round through the executor
  do_read_body();
}

void HttpSession::do_read_body() {
  beast_http::async_read(stream_, buffer_, *parser_,
                         beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

void HttpSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) return refuse(ec);
  if (beast::websocket::is_upgrade(parser_->get())) return upgrade();
  handle();
}

// A request that could not be read whole: answered when the client can still hear it, then closed.
void HttpSession::refuse(beast::error_code ec) {
  if (is_quiet_end(ec)) return do_close();
  if (ec.category() != beast_http::make_error_code(beast_http::error::bad_target).category()) return fail(ec, "read");
  if (method_.empty()) method_ = target_ = "-";  // not even a request line to log
  keep_alive_ = false;
  if (ec == beast_http::error::body_limit)
    return answer(error_response(
        ApiError(413, "body_too_large", "the body is over " + std::to_string(shared_.limits.body) + " bytes")));
  if (ec == beast_http::error::header_limit)
    return answer(error_response(
        ApiError(431, "header_too_large", "the header is over " + std::to_string(shared_.limits.header) + " bytes")));
  answer(error_response(ApiError(400, "malformed_request", "not an HTTP/1.1 request: " + ec.message())));
}

void HttpSession::handle() {
  version_ = parser_->get().version();
  keep_alive_ = parser_->get().keep_alive();
  ApiRequest api = to_api_request(parser_->release());
  api.id = id_;
  shared_.site.handle(api, [self = shared_from_this()](ApiResponse response) {
    // From a worker after a solve, or inline: either way the answer is written on the strand.
    net::dispatch(self->stream_.get_executor(),
                  [self, response = std::move(response)]() mutable { self->answer(std::move(response)); });
  });
}

void HttpSession::upgrade() {
  const std::string path = target_.substr(0, target_.find('?'));
  const auto stream = std::find_if(shared_.streams.begin(), shared_.streams.end(),
                                   [&path](const StreamEndpoint& s) { return s.path == path; });
  if (stream == shared_.streams.end()) {
    std::string paths;
    for (const StreamEndpoint& s : shared_.streams) paths += (paths.empty() ? "" : ", ") + s.path;
    return refuse_upgrade(ApiError(404, "not_found", "no WebSocket at " + path + " (the streams: " + paths + ")"));
  }
  // Another site's page must not watch through a visitor's browser (cross-site WebSocket hijacking).
  const auto& request = parser_->get();
  const std::string origin(request[beast_http::field::origin]);
  if (!origin_allowed(shared_.access, origin, std::string(request[beast_http::field::host])))
    return refuse_upgrade(ApiError(
        403, "origin_not_allowed",
        "WebSocket from origin " + origin + " refused: only the page's own origin, or one given to --allow-origins"));
  std::string offered;  // the header may come more than once: one list
  for (const auto& field : boost::make_iterator_range(request.equal_range(beast_http::field::sec_websocket_protocol)))
    offered += (offered.empty() ? "" : ",") + std::string(field.value());
  std::string subprotocol = chosen_subprotocol(offered, stream->subprotocols);
  if (!stream->subprotocols.empty() && subprotocol.empty()) {
    std::string spoken;
    for (const std::string& s : stream->subprotocols) spoken += (spoken.empty() ? "" : " or ") + s;
    return refuse_upgrade(
        ApiError(400, "unsupported_subprotocol", path + " speaks " + spoken + ": offer one in Sec-WebSocket-Protocol"));
  }
  log_request(method_, target_, 101, Clock::now() - started_, 0);
  start_stream(*stream, std::move(subprotocol));
}

void HttpSession::refuse_upgrade(const ApiError& error) {
  keep_alive_ = false;
  answer(error_response(error));
}

// The socket moves to the streams' io_context, where its session runs from now on.
void HttpSession::start_stream(const StreamEndpoint& endpoint, std::string subprotocol) {
  const auto& request = parser_->get();
  ClientHandshake handshake{std::move(subprotocol), target_.substr(std::min(target_.size(), target_.find('?') + 1)),
                            std::string(request[beast_http::field::authorization])};
  tcp::socket socket = stream_.release_socket();
  beast::error_code ec;
  const tcp protocol = socket.local_endpoint(ec).protocol();
  const tcp::socket::native_handle_type handle = socket.release(ec);
  if (ec) return fail(ec, "upgrade");
  tcp::socket moved(*shared_.stream_loop.context(), protocol, handle);
  std::make_shared<WebSocketSession>(std::move(moved), endpoint.service, shared_.limits, std::move(handshake),
                                     std::move(slot_))
      ->run(parser_->release());
}

std::string chosen_subprotocol(const std::string& offered, const std::vector<std::string>& spoken) {
  std::size_t start = 0;
  while (start <= offered.size()) {
    const std::size_t end = std::min(offered.find(',', start), offered.size());
    std::string item = offered.substr(start, end - start);
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (std::find(spoken.begin(), spoken.end(), item) != spoken.end()) return item;
    start = end + 1;
  }
  return "";
}

void HttpSession::answer(ApiResponse api) {
  auto& response = response_.emplace(static_cast<beast_http::status>(api.status), version_);
  // The security headers of every answer; the version is GET /api/health's to tell, no one else's.
  response.set(beast_http::field::server, "bopbop");
  if (!api.content_type.empty()) response.set(beast_http::field::content_type, api.content_type);
  response.set("X-Content-Type-Options", "nosniff");
  response.set("Referrer-Policy", "no-referrer");
  response.set("Content-Security-Policy", content_security_policy(api));
  // A handler's header replaces the session's of that name, except Vary, whose reasons add up
  // (Origin for CORS, Accept-Encoding for a precompressed file).
  for (const auto& [name, value] : api.headers) {
    if (name == "Vary")
      response.insert(name, value);
    else
      response.set(name, value);
  }
  response.keep_alive(keep_alive_);
  const std::size_t length = api.body.size();
  if (method_ != "HEAD") response.body() = std::move(api.body);
  // A 204 carries no Content-Length at all (RFC 9110 8.6).
  if (response.result() != beast_http::status::no_content) response.prepare_payload();
  if (method_ == "HEAD") response.content_length(length);  // the GET's length, without its body
  stream_.expires_after(shared_.limits.idle);
  beast_http::async_write(stream_, response,
                          beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), response.need_eof()));
}

void HttpSession::on_write(bool close, beast::error_code ec, std::size_t bytes) {
  log_request(method_, target_, response_->result_int(), Clock::now() - started_, bytes);
  if (ec) return fail(ec, "write");
  response_.reset();
  method_.clear();
  if (close) return do_close();
  do_read();
}

// A FIN after the answer, then whatever the client still sends is read and dropped until it
// closes (kLinger at most): closing with unread data would reset the connection, and a reset
// can destroy the answer before the client reads it (a 413 sent while the body still comes).
void HttpSession::do_close() {
  beast::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  if (ec) return;
  buffer_.clear();
  stream_.expires_after(kLinger);
  do_drain();
}

void HttpSession::do_drain() {
  stream_.async_read_some(buffer_.prepare(4096), [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (!ec) self->do_drain();
  });
}

}  // namespace bopbop::http
