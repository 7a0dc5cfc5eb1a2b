#pragma once
// Who may change what everyone watches, and which pages may talk to the server (docs/api.md, "Access"):
// - an optional access token: when set, every request that changes something (PUT, POST,
//   DELETE) needs "Authorization: Bearer <token>"; reading and watching stay open;
// - WebSocket upgrades only from the page's own origin, or from an allow-list;
// - CORS only for the allow-listed origins (off by default);
// - the security headers every answer carries.
// Plain strings, no Beast: the router and the sessions both use it.
#include "message.hpp"

#include <string>
#include <vector>

namespace bopbop::http {

struct AccessPolicy {
  std::string token;                 // empty: no token needed
  std::vector<std::string> origins;  // allowed besides the same origin ("https://lab.example:8443")
};

/// The token's accepted form (checked at start): 8 to 256 visible ASCII characters, no spaces.
bool token_well_formed(const std::string& token);
/// "a,b" into origins, each scheme://host[:port] with no path (throws std::invalid_argument).
std::vector<std::string> parse_origins(const std::string& list);

/// PUT, POST, DELETE, PATCH: the methods that change something.
bool changes_state(const std::string& method);
/// Whether `authorization` (the header as sent) carries the policy's token; compared in constant
/// time so that the answer's timing tells nothing of the token.
bool authorized(const AccessPolicy& policy, const std::string& authorization);
/// A WebSocket client's credential, in the form of an Authorization header: the header it sent,
/// else "Bearer <token>" from a token= in its query (a browser cannot set headers on a WebSocket),
/// else "". Check it with authorized().
std::string websocket_credential(const std::string& authorization, const std::string& query);
/// A browser's WebSocket upgrade may come from the page's own origin (http or https on the Host
/// the request names) or from the allow-list; a request with no Origin is no browser's.
bool origin_allowed(const AccessPolicy& policy, const std::string& origin, const std::string& host);
/// Whether `origin` is on the allow-list (CORS: the same origin needs no header).
bool cross_origin_allowed(const AccessPolicy& policy, const std::string& origin);

/// 401 with WWW-Authenticate, for a changing request without the token.
ApiResponse unauthorized_response(const std::string& method);
/// The CORS preflight's answer for an allow-listed origin (add_cors_headers says which).
ApiResponse preflight_response();
/// Access-Control-Allow-Origin and Vary on an answer to an allow-listed origin.
void add_cors_headers(ApiResponse& response, const std::string& origin);

/// A page's Content-Security-Policy header: the policy its own <meta http-equiv> declares (which
/// holds the hash of its import map), plus what only a header can say (frame-ancestors). Other
/// answers get a policy that allows nothing, since none of them is a page.
std::string content_security_policy(const ApiResponse& response);

}  // namespace bopbop::http
