#include "site.hpp"

#include <algorithm>

namespace bopbop::http {

Site::Site(const AccessPolicy& access, const StaticFiles& web, RequestHandler api,
           std::vector<std::string> stream_paths)
    : access_(access), web_(web), api_(std::move(api)), stream_paths_(std::move(stream_paths)) {}

void Site::handle(const ApiRequest& request, Responder respond) const {
  const bool is_api = request.path == "/api" || request.path.rfind("/api/", 0) == 0;
  if (!request.origin.empty() && cross_origin_allowed(access_, request.origin)) {
    respond = [respond = std::move(respond), origin = request.origin](ApiResponse response) {
      add_cors_headers(response, origin);
      respond(std::move(response));
    };
    if (is_api && request.method == "OPTIONS") return respond(preflight_response());
  }
  if (changes_state(request.method) && !authorized(access_, request.authorization))
    return respond(unauthorized_response(request.method));
  if (is_api) return api_(request, respond);
  if (std::find(stream_paths_.begin(), stream_paths_.end(), request.path) != stream_paths_.end()) {
    ApiResponse response = error_response(ApiError(
        426, "upgrade_required", request.path + " is a WebSocket: connect with an Upgrade: websocket request"));
    response.headers.emplace_back("Upgrade", "websocket");
    return respond(std::move(response));
  }
  respond(web_.serve(request));
}

}  // namespace bopbop::http
