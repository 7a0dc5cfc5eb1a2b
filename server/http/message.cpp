#include "message.hpp"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace bopbop::http {

namespace {

bool is_json(const std::string& content_type) {
  std::string type;  // the media type before any parameters, in lower case, without spaces
  for (const char c : content_type.substr(0, content_type.find(';')))
    if (c != ' ') type += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return type == "application/json";
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::string strong_etag(const std::string& body) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : body) hash = (hash ^ c) * 1099511628211ull;
  char text[19];
  std::snprintf(text, sizeof text, "\"%016llx\"", static_cast<unsigned long long>(hash));
  return text;
}

bool if_none_match_names(const std::string& if_none_match, const std::string& etag) {
  std::istringstream in(if_none_match);
  for (std::string tag; std::getline(in, tag, ',');) {
    tag.erase(0, tag.find_first_not_of(" \t"));
    tag.erase(tag.find_last_not_of(" \t") + 1);
    if (tag.rfind("W/", 0) == 0) tag.erase(0, 2);
    if (tag == "*" || tag == etag) return true;
  }
  return false;
}

std::string percent_decode(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      out += text[i];
      continue;
    }
    const int hi = i + 2 < text.size() ? hex_digit(text[i + 1]) : -1, lo = hi >= 0 ? hex_digit(text[i + 2]) : -1;
    if (lo < 0) throw ApiError(400, "bad_path", "malformed percent-encoding in " + text);
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  if (out.find('\0') != std::string::npos) throw ApiError(400, "bad_path", "the path holds a NUL byte");
  return out;
}

nlohmann::json json_body(const ApiRequest& request, bool required) {
  if (request.body.empty()) {
    if (required) throw ApiError(400, "malformed_json", "the request needs a JSON object as its body");
    return nullptr;
  }
  if (!is_json(request.content_type))
    throw ApiError(
        415, "unsupported_media_type",
        "the body must be JSON, sent with Content-Type: application/json (got '" + request.content_type + "')");
  nlohmann::json body;
  try {
    body = nlohmann::json::parse(request.body);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number past double
    throw ApiError(400, "malformed_json", std::string("the body is not valid JSON: ") + e.what());
  }
  if (!body.is_object())
    throw ApiError(400, "malformed_json", std::string("the body must be a JSON object, got ") + body.type_name());
  return body;
}

ApiResponse json_response(int status, const nlohmann::json& body) {
  ApiResponse response;
  response.status = status;
  // Messages quote what the client sent (a path, a header, a bad body): bytes that are not UTF-8
  // go out as U+FFFD instead of throwing, so that every refusal still gets its answer.
  response.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return response;
}

ApiResponse error_response(const ApiError& error) {
  nlohmann::json detail = {{"code", error.code()}, {"message", error.what()}};
  if (!error.field().empty()) detail["field"] = error.field();
  ApiResponse response = json_response(error.status(), {{"error", detail}});
  if (error.retry_after() > 0) response.headers.emplace_back("Retry-After", std::to_string(error.retry_after()));
  return response;
}

ApiResponse internal_error_response(const RequestLine& request, const std::string& what) {
  const std::string id = std::to_string(request.id);
  // One write of the whole line, so that lines from several threads do not interleave.
  std::cerr << ("bopbop serve: 500 on request " + id + " (" + request.method + " " + request.path + "): " + what +
                "\n");
  ApiResponse response = error_response(
      ApiError(500, "internal_error", "the server failed on this request; its log has the reason under request " + id));
  response.headers.emplace_back("X-Request-Id", id);
  return response;
}

}  // namespace bopbop::http
