#pragma once
// Where a request read by a session goes, before any handler sees it (docs/architecture.md):
// the access policy first (CORS for an allow-listed origin and its preflight; a changing request
// without the token is 401 before anything is read), then /api/... to the API's handler, a plain
// GET of a WebSocket path to 426, and every other path to the front end's static files. Knows no
// gait: the API is a callback.
#include "access_control.hpp"
#include "message.hpp"
#include "static_files.hpp"

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace bopbop::http {

/// Answers a request through the responder exactly once, now or later from another thread; never throws.
using RequestHandler = std::function<void(const ApiRequest&, const Responder&)>;

class Site {
 public:
  /// `api` takes the paths /api and /api/...; `stream_paths` are the WebSocket endpoints.
  Site(const AccessPolicy& access, const StaticFiles& web, RequestHandler api, std::vector<std::string> stream_paths);

  /// A new request's id: 1, 2, ... in the order the sessions read them (the access log's numbers).
  unsigned long next_request_id() const { return ++requests_; }
  unsigned long requests() const { return requests_.load(); }  // requests read since the start

  void handle(const ApiRequest& request, Responder respond) const;

 private:
  const AccessPolicy& access_;
  const StaticFiles& web_;
  RequestHandler api_;
  std::vector<std::string> stream_paths_;
  mutable std::atomic<unsigned long> requests_{0};
};

}  // namespace bopbop::http
