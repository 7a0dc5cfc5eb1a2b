#include "optimization_jobs.hpp"

#include "study/study_io.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

struct OptimizationJobs::Job : JobTable::Job {
  std::shared_ptr<const Robot> robot;  // the body it searches on: the one when it started
  GaitParameters start;
  study::OptimizeOptions options;
  // Written by the job's thread under the table's mutex.
  int evaluations = 0;
  std::optional<double> best;                   // criterion_unit()
  std::optional<study::OptimizeResult> result;  // once done or cancelled
  std::string error;                            // failed: why

  nlohmann::json progress_json() const {
    return {{"id", std::to_string(id)},
            {"state", state_name()},
            {"criterion", study::criterion_name(options.criterion)},
            {"evaluations", evaluations},
            {"max_evaluations", options.max_evaluations},
            {"best", best ? nlohmann::json(*best) : nlohmann::json(nullptr)},
            {"elapsed", elapsed()}};
  }
};

namespace {

// A search at its cap takes seconds: a refused client may try again after this.
constexpr int kOptimizationRetryAfter = 5;

}  // namespace

const OptimizationJobs::Job& OptimizationJobs::record_of(const JobTable::Job& job) {
  return static_cast<const Job&>(job);
}

OptimizationJobs::OptimizationJobs(const ApiLimits& limits)
    : table_({"optimization", "too_many_optimizations", limits.optimizations_running, limits.optimizations_kept,
              kOptimizationRetryAfter}) {}

std::string OptimizationJobs::start(std::shared_ptr<const Robot> robot, const GaitParameters& start,
                                    study::OptimizeOptions options) {
  auto job = std::make_shared<Job>();
  job->robot = std::move(robot);
  job->start = start;
  job->options = std::move(options);
  job->options.threads = JobTable::solver_threads();
  job->options.cancel = &job->cancel;
  Job& record = *job;
  job->options.progress = [this, &record](int evaluations, double best) {
    table_.locked([&] {
      record.evaluations = evaluations;
      record.best = best;
    });
  };
  return table_.start(job, [this, &record] { return run(record); });
}

bool OptimizationJobs::run(Job& job) {
  try {
    study::OptimizeResult result = study::optimize_gait(*job.robot, job.start, job.options);
    table_.locked([&] {
      job.evaluations = result.evaluations;
      job.best = result.value;
      job.result = std::move(result);
    });
    return true;
  } catch (const InfeasibleGait& e) {
    table_.locked([&] { job.error = e.what(); });
    return false;
  }
}

std::optional<nlohmann::json> OptimizationJobs::describe(const std::string& id) const {
  std::optional<nlohmann::json> body;
  table_.read(id, [&](const JobTable::Job& job) {
    const Job& search = record_of(job);
    body = search.progress_json();
    if (search.result && search.state != JobTable::State::running)
      (*body)["result"] = study::optimization_json(*search.result);
    if (search.state == JobTable::State::failed) (*body)["error"] = {{"code", "infeasible"}, {"message", search.error}};
  });
  return body;
}

nlohmann::json OptimizationJobs::list() const {
  nlohmann::json jobs = nlohmann::json::array();
  table_.for_each([&](const JobTable::Job& job) { jobs.push_back(record_of(job).progress_json()); });
  return {{"optimizations", jobs}};
}

bool OptimizationJobs::cancel(const std::string& id) { return table_.cancel(id); }

void OptimizationJobs::stop_all() { table_.stop_all(); }

}  // namespace bopbop::api
