#pragma once
// Sweep jobs of the REST API: POST /api/sweeps starts one on its own thread (run_sweep over a grid
// of one axis or more), GET follows its progress and then gives its results. Bounded on purpose: a
// few jobs at once (429 beyond), a few hundred points each, the last few kept (job_table.hpp).
#include "api_limits.hpp"
#include "job_table.hpp"

#include "study/gait_grid.hpp"

#include "engine/offline_stage.hpp"

#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace bopbop::api {

class SweepJobs {
 public:
  /// `announce` gets each progress message ({"type":"sweep", ...}) for the WebSocket clients.
  SweepJobs(const ApiLimits& limits, std::function<void(std::string)> announce);

  /// Starts solving the points of `grid` (study::grid_gaits(): checked already) on `robot`, on a
  /// thread of its own; returns the job's id.
  /// @throws ApiError 429 too_many_sweeps when limits.sweeps_running jobs already run.
  std::string start(std::shared_ptr<const Robot> robot, const study::GaitGrid& grid);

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
  static const Job& record_of(const JobTable::Job& job);  // the table's job is one of ours
  void run(Job& job);
  void progress(Job& job, int done, int total);

  std::function<void(std::string)> announce_;
  JobTable table_;
};

}  // namespace bopbop::api
