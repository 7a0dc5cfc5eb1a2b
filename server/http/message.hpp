#pragma once
// What the handlers see of HTTP: a request and a response as plain strings, so that the handlers,
// static files and presets compile without Beast (only the sessions include it), and the error
// answer every refusal takes: {"error": {"code", "message", "field"}}.
#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace bopbop::http {

/// What the log says of a request: its id and its request line.
struct RequestLine {
  unsigned long id = 0;
  std::string method, path;
};

struct ApiRequest {
  std::string method;           // "GET", "PUT", ...
  std::string path;             // the target before '?', still percent-encoded
  std::string query;            // after '?', without it
  std::string content_type;     // the Content-Type header, as sent
  std::string accept;           // the Accept header, as sent
  std::string if_none_match;    // the If-None-Match header, as sent (ETags of a cached body)
  std::string accept_encoding;  // the Accept-Encoding header, as sent
  std::string authorization;    // the Authorization header, as sent
  std::string origin;           // the Origin header (browsers send it on cross-origin and changing requests)
  std::string body;
  unsigned long id = 0;  // the server's number for the request (Site::next_request_id)
  RequestLine line() const { return {id, method, path}; }
};

struct ApiResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // besides Content-Type and Content-Length
};

/// Called exactly once with the answer, from any thread (a solve answers from a worker).
using Responder = std::function<void(ApiResponse)>;

/// A refused request (api.md "Errors"): the status, a code, a message naming the field and the
/// accepted range, and the field itself when there is one.
class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& message, std::string field = "")
      : std::runtime_error(message), status_(status), code_(std::move(code)), field_(std::move(field)) {}
  /// A refusal the client may try again after a while (429, 503): sent as Retry-After.
  static ApiError busy(int status, std::string code, const std::string& message, int retry_after_seconds) {
    ApiError error(status, std::move(code), message);
    error.retry_after_ = retry_after_seconds;
    return error;
  }
  int status() const { return status_; }
  int retry_after() const { return retry_after_; }  // seconds; 0: no Retry-After
  const std::string& code() const { return code_; }
  const std::string& field() const { return field_; }

 private:
  int status_;
  std::string code_, field_;
  int retry_after_ = 0;
};

/// `text` with its %XX escapes decoded, once.
/// @throws ApiError 400 bad_path for a malformed escape or a decoded NUL byte.
std::string percent_decode(const std::string& text);

/// A strong validator of `body`: its 64-bit FNV-1a hash, quoted (RFC 9110 8.8.3). The same body
/// gives the same tag in every run, so a tag outlives a restart whose data did not change.
std::string strong_etag(const std::string& body);

/// Whether an If-None-Match header (RFC 9110 13.1.2) names `etag`: "*", or a comma-separated
/// list of tags compared weakly (W/ ignored).
bool if_none_match_names(const std::string& if_none_match, const std::string& etag);

/// The body as a JSON object; null when empty and allowed to be. Throws ApiError: 400 for a
/// missing or malformed body, 415 for one not sent as application/json.
nlohmann::json json_body(const ApiRequest& request, bool required);

ApiResponse json_response(int status, const nlohmann::json& body);
ApiResponse error_response(const ApiError& error);

/// The answer to an error that is not the client's (a handler's bug, a full disk): 500 with the
/// request's id to quote, and the error's text only on standard error with the request line, since
/// it may tell a client what it should not know (paths, internals).
ApiResponse internal_error_response(const RequestLine& request, const std::string& what);

}  // namespace bopbop::http
