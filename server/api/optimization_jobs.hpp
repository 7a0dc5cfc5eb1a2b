#pragma once
// Searches for the cheapest gait as REST jobs: POST /api/optimizations starts one on its own
// thread (study::optimize_gait), GET follows its progress (solves so far, the best value) and then
// gives its result; DELETE stops it between polls with the best gait found. Bounded as sweeps are
// (job_table.hpp): a few at once, a few thousand solves each, the last few kept.
#include "api_limits.hpp"
#include "job_table.hpp"

#include "study/gait_optimizer.hpp"

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>

namespace bopbop::api {

class OptimizationJobs {
 public:
  explicit OptimizationJobs(const ApiLimits& limits);

  /// Starts the search from `start` with `options` (study::check_search(): checked already) on
  /// `robot`, on a thread of its own; returns the job's id.
  /// @throws ApiError 429 too_many_optimizations when limits.optimizations_running jobs already run.
  std::string start(std::shared_ptr<const Robot> robot, const GaitParameters& start, study::OptimizeOptions options);

  /// {"id", "state", "criterion", "evaluations", "max_evaluations", "best", "elapsed"}, then
  /// "result" (done or cancelled) or "error" (failed: the start has no periodic gait); nullopt
  /// for an unknown id.
  std::optional<nlohmann::json> describe(const std::string& id) const;
  nlohmann::json list() const;         ///< {"optimizations": [progress, ...]}, oldest first
  bool cancel(const std::string& id);  ///< stops the search between polls; false for an unknown id
  void stop_all();                     ///< cancels every job and waits for them

 private:
  struct Job;
  static const Job& record_of(const JobTable::Job& job);  // the table's job is one of ours
  bool run(Job& job);

  JobTable table_;
};

}  // namespace bopbop::api
