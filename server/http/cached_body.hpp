#pragma once
// A response body that is costly to make and never changes while the server runs (GET
// /api/figures: two sweeps, about half a second on two cores). It is made once, on a worker
// thread, when it is first asked for; the requests that arrive meanwhile wait for that same
// computation, and every later one is answered from memory with an ETag, so that a client
// holding the body gets 304 Not Modified.
#include "message.hpp"

#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace bopbop::http {

class CachedBody {
 public:
  /// `make` returns the JSON body; it runs through `off_loop` (a worker thread), at most once at a
  /// time, and again only after it threw.
  CachedBody(std::function<std::string()> make, std::function<void(std::function<void()>)> off_loop);

  /// Answers through `respond` exactly once: now when the body is made, else once it is. 200 with
  /// the body, or 304 when `if_none_match` (the request's If-None-Match) names its ETag. When
  /// `make` threw, an ApiError's answer, or a 500 that names `request` (the error goes to the log).
  void respond(Responder respond, const std::string& if_none_match, const RequestLine& request);

 private:
  struct Body {
    std::string json, etag;
  };
  void make_body();
  static ApiResponse response_for(const Body& body, const std::string& if_none_match);

  std::function<std::string()> make_;
  std::function<void(std::function<void()>)> off_loop_;
  std::mutex mutex_;
  std::shared_ptr<const Body> body_;  // null until made
  std::vector<std::function<void(const std::shared_ptr<const Body>&, std::exception_ptr)>> waiting_;
  bool making_ = false;
};

}  // namespace bopbop::http
