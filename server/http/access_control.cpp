#include "access_control.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

namespace bopbop::http {

namespace {

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

bool visible_ascii(char c) { return c > ' ' && c < 0x7f; }

// Equal length and equal bytes, looking at every byte whatever the first difference.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char difference = 0;
  for (std::size_t i = 0; i < a.size(); ++i) difference |= static_cast<unsigned char>(a[i] ^ b[i]);
  return difference == 0;
}

bool iequals_prefix(const std::string& text, const std::string& prefix) {
  return text.size() >= prefix.size() && std::equal(prefix.begin(), prefix.end(), text.begin(), [](char a, char b) {
           return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
         });
}

// The meta policy of an HTML page, or empty: <meta http-equiv="Content-Security-Policy" content="...">.
std::string meta_policy(const std::string& html) {
  const std::size_t tag = html.find("http-equiv=\"Content-Security-Policy\"");
  if (tag == std::string::npos) return "";
  const std::string key = "content=\"";
  const std::size_t start = html.find(key, tag);
  const std::size_t close = html.find('>', tag);
  if (start == std::string::npos || start > close) return "";
  const std::size_t end = html.find('"', start + key.size());
  return end == std::string::npos ? "" : html.substr(start + key.size(), end - start - key.size());
}

}  // namespace

bool token_well_formed(const std::string& token) {
  return token.size() >= 8 && token.size() <= 256 && std::all_of(token.begin(), token.end(), visible_ascii);
}

std::vector<std::string> parse_origins(const std::string& list) {
  std::vector<std::string> origins;
  std::istringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    const std::string origin = trimmed(item);
    if (origin.empty()) continue;
    const std::size_t scheme = origin.find("://");
    const bool web_scheme = origin.rfind("http://", 0) == 0 || origin.rfind("https://", 0) == 0;
    if (!web_scheme || origin.size() == scheme + 3 || origin.find('/', scheme + 3) != std::string::npos ||
        !std::all_of(origin.begin(), origin.end(), visible_ascii))
      throw std::invalid_argument("each origin must be scheme://host[:port] with http or https and no path, got '" +
                                  origin + "'");
    origins.push_back(origin);
  }
  return origins;
}

bool changes_state(const std::string& method) {
  return method == "PUT" || method == "POST" || method == "DELETE" || method == "PATCH";
}

bool authorized(const AccessPolicy& policy, const std::string& authorization) {
  if (policy.token.empty()) return true;
  const std::string scheme = "Bearer ";
  if (!iequals_prefix(authorization, scheme)) return false;
  return same_secret(trimmed(authorization.substr(scheme.size())), policy.token);
}

std::string websocket_credential(const std::string& authorization, const std::string& query) {
  if (!authorization.empty()) return authorization;
  std::istringstream in(query);
  for (std::string item; std::getline(in, item, '&');) {
    if (item.rfind("token=", 0) != 0) continue;
    try {
      return "Bearer " + percent_decode(item.substr(6));
    } catch (const ApiError&) {
      return "";  // a malformed token is no token
    }
  }
  return "";
}

bool cross_origin_allowed(const AccessPolicy& policy, const std::string& origin) {
  return std::find(policy.origins.begin(), policy.origins.end(), origin) != policy.origins.end();
}

bool origin_allowed(const AccessPolicy& policy, const std::string& origin, const std::string& host) {
  if (origin.empty()) return true;
  if (!host.empty() && (origin == "http://" + host || origin == "https://" + host)) return true;
  return cross_origin_allowed(policy, origin);
}

ApiResponse unauthorized_response(const std::string& method) {
  ApiResponse response = error_response(
      ApiError(401, "unauthorized", method + " needs the server's access token: send Authorization: Bearer <token>"));
  response.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"bopbop\"");
  return response;
}

ApiResponse preflight_response() {
  ApiResponse response;
  response.status = 204;
  response.content_type.clear();
  response.headers.emplace_back("Access-Control-Allow-Methods", "GET, HEAD, PUT, POST, DELETE");
  response.headers.emplace_back("Access-Control-Allow-Headers", "Content-Type, Authorization, Accept");
  response.headers.emplace_back("Access-Control-Max-Age", "600");
  return response;
}

void add_cors_headers(ApiResponse& response, const std::string& origin) {
  response.headers.emplace_back("Access-Control-Allow-Origin", origin);
  response.headers.emplace_back("Vary", "Origin");
}

std::string content_security_policy(const ApiResponse& response) {
  if (response.content_type.rfind("text/html", 0) == 0) {
    const std::string page = meta_policy(response.body);
    return (page.empty() ? "default-src 'self'; object-src 'none'; base-uri 'none'" : page) +
           "; frame-ancestors 'none'";
  }
  return "default-src 'none'; frame-ancestors 'none'";
}

}  // namespace bopbop::http
