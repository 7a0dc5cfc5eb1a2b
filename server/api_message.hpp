#pragma once
// What the REST handlers see of HTTP: a request and a response as plain strings, so that the
// handlers, static files and presets compile without Beast (only the sessions include it).
#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace bopbop::server {

struct ApiRequest {
  std::string method;        // "GET", "PUT", ...
  std::string path;          // the target before '?', still percent-encoded
  std::string query;         // after '?', without it
  std::string content_type;  // the Content-Type header, as sent
  std::string accept;        // the Accept header, as sent
  std::string body;
};

struct ApiResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // besides Content-Type and Content-Length
};

// Called exactly once with the answer, from any thread (a solve answers from a worker).
using Responder = std::function<void(ApiResponse)>;

// A refused request (api.md "Errors"): the status, a code, a message naming the field and the
// accepted range, and the field itself when there is one.
class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& message, std::string field = "")
      : std::runtime_error(message), status_(status), code_(std::move(code)), field_(std::move(field)) {}
  int status() const { return status_; }
  const std::string& code() const { return code_; }
  const std::string& field() const { return field_; }

 private:
  int status_;
  std::string code_, field_;
};

ApiResponse json_response(int status, const nlohmann::json& body);
ApiResponse error_response(const ApiError& error);

// The answer to whatever a handler threw: ApiError as it says, ParameterError 400,
// InfeasibleGait 422, a full Director mailbox 503, anything else 500.
ApiResponse response_for_exception(std::exception_ptr error);

}  // namespace bopbop::server
