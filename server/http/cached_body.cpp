#include "cached_body.hpp"

#include <utility>

namespace bopbop::http {

namespace {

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
    const std::string etag = strong_etag(json);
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
  if (if_none_match_names(if_none_match, body.etag)) {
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
