// CachedBody, the cache of GET /api/figures: requests that arrive while the body is being made
// share that one computation, later ones are answered from memory (304 when they hold its ETag),
// and a computation that failed is tried again by the next request.
#include "http/cached_body.hpp"

#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace bopbop::http {
namespace {

// The request the answers are for: a 500 names its id.
const RequestLine kRequest{7, "GET", "/api/figures"};

// A worker pool the test runs by hand, so that it decides when the body gets made.
struct ManualWorker {
  std::vector<std::function<void()>> jobs;
  std::function<void(std::function<void()>)> post() {
    return [this](std::function<void()> job) { jobs.push_back(std::move(job)); };
  }
  void run() {
    std::vector<std::function<void()>> now;
    now.swap(jobs);
    for (auto& job : now) job();
  }
};

std::string header(const ApiResponse& response, const std::string& name) {
  for (const auto& [key, value] : response.headers)
    if (key == name) return value;
  return "";
}

TEST(CachedBody, RequestsWhileItIsMadeShareOneComputationAndLaterOnesNone) {
  ManualWorker worker;
  int made = 0;
  CachedBody cache([&made] { return "{\"made\": " + std::to_string(++made) + "}"; }, worker.post());
  std::vector<ApiResponse> answers;
  const Responder keep = [&answers](ApiResponse r) { answers.push_back(std::move(r)); };

  for (int i = 0; i < 3; ++i) cache.respond(keep, "", kRequest);
  EXPECT_EQ(worker.jobs.size(), 1u);
  EXPECT_TRUE(answers.empty());
  worker.run();
  ASSERT_EQ(answers.size(), 3u);
  for (const ApiResponse& a : answers) {
    EXPECT_EQ(a.status, 200);
    EXPECT_EQ(a.body, "{\"made\": 1}");
    EXPECT_EQ(header(a, "ETag"), header(answers[0], "ETag"));
    EXPECT_EQ(header(a, "Cache-Control"), "no-cache");
  }

  cache.respond(keep, "", kRequest);
  EXPECT_TRUE(worker.jobs.empty());
  ASSERT_EQ(answers.size(), 4u);
  EXPECT_EQ(answers[3].body, "{\"made\": 1}");
  EXPECT_EQ(made, 1);
}

TEST(CachedBody, IfNoneMatchWithItsEtagIsNotModified) {
  ManualWorker worker;
  CachedBody cache([] { return std::string("{}"); }, worker.post());
  std::vector<ApiResponse> answers;
  const Responder keep = [&answers](ApiResponse r) { answers.push_back(std::move(r)); };
  cache.respond(keep, "", kRequest);
  worker.run();
  const std::string etag = header(answers.at(0), "ETag");
  ASSERT_FALSE(etag.empty());

  for (const std::string& tag : {etag, "W/" + etag, "\"x\" , " + etag, std::string("*")})
    cache.respond(keep, tag, kRequest);
  cache.respond(keep, "\"x\"", kRequest);
  ASSERT_EQ(answers.size(), 6u);  // the first, the four that hold the ETag, the one that does not
  for (std::size_t i = 1; i < 5; ++i) {
    EXPECT_EQ(answers[i].status, 304) << i;
    EXPECT_EQ(answers[i].body, "") << i;
    EXPECT_EQ(answers[i].content_type, "") << i;
    EXPECT_EQ(header(answers[i], "ETag"), etag) << i;
  }
  EXPECT_EQ(answers[5].status, 200);
  EXPECT_EQ(answers[5].body, "{}");
}

TEST(CachedBody, AFailureAnswersEveryWaitingRequestAndTheNextOneTriesAgain) {
  ManualWorker worker;
  int attempts = 0;
  CachedBody cache(
      [&attempts]() -> std::string {
        if (++attempts == 1) throw std::runtime_error("no gait");
        return "{}";
      },
      worker.post());
  std::vector<ApiResponse> answers;
  const Responder keep = [&answers](ApiResponse r) { answers.push_back(std::move(r)); };
  cache.respond(keep, "", kRequest);
  cache.respond(keep, "", kRequest);
  worker.run();
  ASSERT_EQ(answers.size(), 2u);
  for (const ApiResponse& a : answers) {
    EXPECT_EQ(a.status, 500);
    EXPECT_EQ(a.body.find("no gait"), std::string::npos) << "the error's text is for the log, not the client";
    EXPECT_NE(a.body.find("request 7"), std::string::npos) << a.body;
  }
  cache.respond(keep, "", kRequest);
  EXPECT_EQ(worker.jobs.size(), 1u);
  worker.run();
  ASSERT_EQ(answers.size(), 3u);
  EXPECT_EQ(answers[2].status, 200);
  EXPECT_EQ(attempts, 2);
}

// The same on real threads: the body is made only once every request has been taken, so all of
// them arrive while it is made, from threads of their own.
TEST(CachedBody, ConcurrentFirstRequestsOnThreadsShareOneComputation) {
  constexpr int kRequests = 8;
  std::mutex mutex;
  std::condition_variable changed;
  int taken = 0, made = 0;
  std::vector<ApiResponse> answers;
  std::vector<std::thread> workers;
  CachedBody cache(
      [&] {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return taken == kRequests; });
        ++made;
        return std::string("{\"figures\": []}");
      },
      [&](std::function<void()> job) {
        std::lock_guard<std::mutex> lock(mutex);
        workers.emplace_back(std::move(job));
      });
  std::vector<std::thread> clients;
  clients.reserve(kRequests);
  for (int i = 0; i < kRequests; ++i)
    clients.emplace_back([&] {
      cache.respond(
          [&](ApiResponse r) {
            std::lock_guard<std::mutex> lock(mutex);
            answers.push_back(std::move(r));
          },
          "", kRequest);
      std::lock_guard<std::mutex> lock(mutex);
      ++taken;
      changed.notify_all();
    });
  for (std::thread& t : clients) t.join();
  for (std::thread& t : workers) t.join();  // started by the clients' requests: no more once they are done
  EXPECT_EQ(workers.size(), 1u);
  EXPECT_EQ(made, 1);
  ASSERT_EQ(answers.size(), static_cast<std::size_t>(kRequests));
  for (const ApiResponse& a : answers) EXPECT_EQ(a.body, "{\"figures\": []}");
}

}  // namespace
}  // namespace bopbop::http
