#include "cached_body.hpp"

#include <cstdint>
#include <cstdio>
#include <sstream>
#include <utility>

namespace bopbop::http {

namespace {

// A strong validator of the body: its 64-bit FNV-1a hash, quoted (RFC 9110 8.8.3). The same
// body gives the same tag in every run, so a tag outlives a restart whose data did not change.
std::string etag_of(const std::string& body) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : body) hash = (hash ^ c) * 1099511628211ull;
  char text[19];
  std::snprintf(text, sizeof text, "\"%016llx\"", static_cast<unsigned long long>(hash));
  return text;
}

// If-None-Match (RFC 9110 13.1.2): "*", or a comma-separated list of tags compared weakly (W/ ignored).
bool names(const std::string& if_none_match, const std::string& etag) {
  std::istringstream in(if_none_match);
  for (std::string tag; std::getline(in, tag, ',');) {
    tag.erase(0, tag.find_first_not_of(" \t"));
    tag.erase(tag.find_last_not_of(" \t") + 1);
    if (tag.rfind("W/", 0) == 0) tag.erase(0, 2);
    if (tag == "*" || tag == etag) return true;
  }
  return false;
}

// What `make` threw, as an answer: only an ApiError's text is meant for the client.
ApiResponse error_answer(const std::exception_ptr& error, const RequestLine& request) {
  try {
    std::rethrow_exception(error);
  } catch (const ApiError& e) {
    return error_response(e);
  } catch (const std::exception& e) {
    return internal_error_response(request, e.what());
  } catch (...) {
    return internal_error_response(request, "an exception that is not a std::exception");
  }
}

}  // namespace

CachedBody::CachedBody(std::function<std::string()> make, std::function<void(std::function<void()>)> off_loop)
    : make_(std::move(make)), off_loop_(std::move(off_loop)) {}

void CachedBody::respond(Responder respond, const std::string& if_none_match, const RequestLine& request) {
  auto answer = [respond = std::move(respond), if_none_match, request](const std::shared_ptr<const Body>& body,
                                                                       const std::exception_ptr& error) {
    respond(error ? error_answer(error, request) : response_for(*body, if_none_match));
  };
  std::unique_lock<std::mutex> lock(mutex_);
  if (body_) {
    const std::shared_ptr<const Body> body = body_;
    lock.unlock();
    return answer(body, nullptr);
  }
  waiting_.push_back(std::move(answer));
  if (std::exchange(making_, true)) return;  // the computation under way answers this request too
  lock.unlock();
  off_loop_([this] { make_body(); });
}

void CachedBody::make_body() {
  std::shared_ptr<const Body> body;
  std::exception_ptr error;
  try {
    std::string json = make_();
    const std::string etag = etag_of(json);
    body = std::make_shared<const Body>(Body{std::move(json), etag});
  } catch (...) {
    error = std::current_exception();
  }
  decltype(waiting_) waiting;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = body;  // still null after a failure: the next request tries again
    making_ = false;
    waiting.swap(waiting_);
  }
  for (auto& answer : waiting) answer(body, error);
}

ApiResponse CachedBody::response_for(const Body& body, const std::string& if_none_match) {
  ApiResponse response;
  if (names(if_none_match, body.etag)) {
    response.status = 304;
    response.content_type.clear();  // a 304 carries no body
  } else {
    response.body = body.json;
  }
  // no-cache: a client asks again each time (a 304 costs nothing), since another server start
  // may serve another robot.
  response.headers = {{"ETag", body.etag}, {"Cache-Control", "no-cache"}};
  return response;
}

}  // namespace bopbop::http
