#pragma once
// The REST handlers' slow work, off the I/O threads: solves, and the presets' fsyncs (which on the
// I/O threads stalled every WebSocket client, docs/reliability.md). Solves are bounded: past
// ApiLimits::solves_waiting running or queued, a 429, so that the queue cannot grow unbounded.
#include "error_answers.hpp"

#include "engine/offline_stage.hpp"
#include "http/message.hpp"

#include <atomic>
#include <functional>
#include <utility>

namespace bopbop::api {

class Workers {
 public:
  /// `off_loop` runs a job on a worker thread.
  Workers(int max_solves_waiting, std::function<void(std::function<void()>)> off_loop)
      : max_waiting_(max_solves_waiting), off_loop_(std::move(off_loop)) {}

  /// Runs `work` (returning the answer) on a worker and answers `respond` with it; what it throws
  /// becomes the error answer of answer_for().
  template <class Work>
  void run(const http::ApiRequest& request, http::Responder respond, Work work);

  /// The same for work that solves. @throws ApiError 429 too_many_solves (Retry-After: 1) when
  /// max_solves_waiting solves already run or wait.
  template <class Work>
  void solve(const http::ApiRequest& request, http::Responder respond, Work work);

  /// solve_gait on `robot`, counted and timed for /api/stats. Throws what solve_gait throws.
  Solution timed_solve(const Robot& robot, const GaitParameters& gait, const SolveOptions& options);
  /// From `neighbour` first (a small change converges in a few iterations), cold if that fails;
  /// `options` as timed_solve's (its warm start is set here).
  Solution solve_warm(const Robot& robot, const GaitParameters& gait, const Solution& neighbour,
                      SolveOptions options = {});

  long solves() const { return solves_.load(); }
  int waiting() const { return waiting_.load(); }
  double mean_solve_time() const;  // s; 0 before the first

 private:
  const int max_waiting_;
  std::function<void(std::function<void()>)> off_loop_;
  std::atomic<long> solves_{0};
  std::atomic<int> waiting_{0};
  std::atomic<double> solve_seconds_{0.0};
};

template <class Work>
void Workers::run(const http::ApiRequest& request, http::Responder respond, Work work) {
  off_loop_([line = request.line(), respond = std::move(respond), work = std::move(work)]() mutable {
    http::ApiResponse response;
    try {
      response = work();
    } catch (...) {
      response = answer_for(std::current_exception(), line);
    }
    respond(std::move(response));
  });
}

template <class Work>
void Workers::solve(const http::ApiRequest& request, http::Responder respond, Work work) {
  if (++waiting_ > max_waiting_) {
    --waiting_;
    throw http::ApiError::busy(
        429, "too_many_solves",
        "at most " + std::to_string(max_waiting_) + " solves run or wait at once; try again in a second", 1);
  }
  run(request, std::move(respond), [this, work = std::move(work)]() mutable {
    struct Done {  // counts the solve out however the work ends
      std::atomic<int>& waiting;
      ~Done() { --waiting; }
    } done{waiting_};
    return work();
  });
}

}  // namespace bopbop::api
