#pragma once
// Sweep jobs of the REST API: POST /api/sweeps starts one on its own thread (run_sweep, warm
// starts along the grid), GET follows its progress and then gives its results. Bounded on
// purpose: a few jobs at once (429 beyond), a few hundred points each, the last few kept.
#include "api_limits.hpp"
#include "study/sweep_runner.hpp"

#include <nlohmann/json_fwd.hpp>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace bopbop::api {

class SweepJobs {
 public:
  /// `announce` gets each progress message ({"type":"sweep", ...}) for the WebSocket clients.
  SweepJobs(const Robot& robot, const ApiLimits& limits, std::function<void(std::string)> announce);
  ~SweepJobs();  // cancels what runs and waits for it
  SweepJobs(const SweepJobs&) = delete;
  SweepJobs& operator=(const SweepJobs&) = delete;

  /// Starts solving `grid` on a thread of its own; returns the job's id.
  /// @throws ApiError 429 too_many_sweeps when limits.sweeps_running jobs already run.
  std::string start(const std::string& parameter, const std::vector<GaitParameters>& grid);

  /// Progress, and the results once finished; nullopt for an unknown id.
  std::optional<nlohmann::json> describe(const std::string& id) const;
  /// The finished results as CSV (api.md "A sweep"); nullopt for an unknown or unfinished job.
  std::optional<std::string> results_csv(const std::string& id) const;
  nlohmann::json list() const;         ///< {"sweeps": [progress, ...]}, oldest first
  bool cancel(const std::string& id);  ///< stops the job between points; false for an unknown id
  int running() const;                 ///< jobs solving now
  void stop_all();                     ///< cancels every job and waits for them

 private:
  struct Job;
  void run(const std::shared_ptr<Job>& job);
  void progress(Job& job, int done, int total);
  void forget_old_jobs();                              // mutex_ held
  int count_running() const;                           // mutex_ held
  nlohmann::json progress_json(const Job& job) const;  // mutex_ held

  const Robot& robot_;
  ApiLimits limits_;
  std::function<void(std::string)> announce_;
  mutable std::mutex mutex_;
  std::map<long, std::shared_ptr<Job>> jobs_;  // by id, oldest first
  long next_id_ = 1;
};

}  // namespace bopbop::api
