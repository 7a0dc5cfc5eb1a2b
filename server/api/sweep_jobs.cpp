#include "sweep_jobs.hpp"

#include "study/study_io.hpp"
#include "study/sweep_runner.hpp"

#include <nlohmann/json.hpp>

#include <sstream>

namespace bopbop::api {

using Clock = JobTable::Clock;

struct SweepJobs::Job : JobTable::Job {
  std::shared_ptr<const Robot> robot;  // the body it solves on: the one when it started
  study::GaitGrid grid;
  std::vector<GaitParameters> gaits;  // the grid's points
  std::atomic<int> done{0};
  std::vector<study::SweepResult> results;  // written by the job's thread under the table's mutex
  // Progress messages: at most one per kAnnounceInterval, and always the last.
  std::mutex announce_mutex;
  Clock::time_point last_announce{};

  // {"id", "state", "parameter" (a grid of one axis), "parameters", "done", "total", "elapsed"}.
  nlohmann::json progress_json() const {
    nlohmann::json parameters = nlohmann::json::array();
    for (const study::GridAxis& axis : grid.axes) parameters.push_back(axis.parameter);
    nlohmann::json out = {{"id", std::to_string(id)}, {"state", state_name()}, {"parameters", parameters},
                          {"done", done.load()},      {"total", gaits.size()}, {"elapsed", elapsed()}};
    if (grid.axes.size() == 1) out["parameter"] = grid.axes[0].parameter;
    return out;
  }
};

namespace {

constexpr auto kAnnounceInterval = std::chrono::milliseconds(100);
// A sweep at its point cap solves in about a second on two cores: a refused client may try again after this.
constexpr int kSweepRetryAfter = 2;

}  // namespace

const SweepJobs::Job& SweepJobs::record_of(const JobTable::Job& job) { return static_cast<const Job&>(job); }

SweepJobs::SweepJobs(const ApiLimits& limits, std::function<void(std::string)> announce)
    : announce_(announce),
      table_({"sweep", "too_many_sweeps", limits.sweeps_running, limits.sweeps_kept, kSweepRetryAfter},
             std::move(announce)) {}

std::string SweepJobs::start(std::shared_ptr<const Robot> robot, const study::GaitGrid& grid) {
  auto job = std::make_shared<Job>();
  job->robot = std::move(robot);
  job->grid = grid;
  job->gaits = study::grid_gaits(grid);
  Job& record = *job;
  return table_.start(
      job,
      [this, &record] {
        run(record);
        return true;  // a point that fails is a result: the sweep itself does not fail
      },
      [](const JobTable::Job& finished) {
        nlohmann::json message = record_of(finished).progress_json();
        message["type"] = "sweep";
        return message.dump();
      });
}

void SweepJobs::run(Job& job) {
  study::SweepOptions options;
  options.threads = JobTable::solver_threads();
  options.cancel = &job.cancel;
  options.progress = [this, &job](int done, int total) { progress(job, done, total); };
  std::vector<study::SweepResult> results = study::run_sweep(*job.robot, job.gaits, options);
  table_.locked([&] { job.results = std::move(results); });
}

void SweepJobs::progress(Job& job, int done, int total) {
  job.done = done;
  {
    std::lock_guard<std::mutex> lock(job.announce_mutex);
    const auto now = Clock::now();
    if (now - job.last_announce < kAnnounceInterval) return;
    job.last_announce = now;
  }
  announce_(nlohmann::json{
      {"type", "sweep"}, {"id", std::to_string(job.id)}, {"state", "running"}, {"done", done}, {"total", total}}
                .dump());
}

std::optional<nlohmann::json> SweepJobs::describe(const std::string& id) const {
  std::optional<nlohmann::json> body;
  table_.read(id, [&](const JobTable::Job& job) {
    const Job& sweep = record_of(job);
    body = sweep.progress_json();
    if (sweep.state != JobTable::State::running) body->update(study::sweep_json(sweep.grid.axes, sweep.results));
  });
  return body;
}

std::optional<std::string> SweepJobs::results_csv(const std::string& id) const {
  std::optional<std::string> csv;
  table_.read(id, [&](const JobTable::Job& job) {
    if (job.state == JobTable::State::running) return;
    std::ostringstream out;
    study::write_sweep_csv(record_of(job).grid.axes, record_of(job).results, out);
    csv = out.str();
  });
  return csv;
}

nlohmann::json SweepJobs::list() const {
  nlohmann::json jobs = nlohmann::json::array();
  table_.for_each([&](const JobTable::Job& job) { jobs.push_back(record_of(job).progress_json()); });
  return {{"sweeps", jobs}};
}

bool SweepJobs::cancel(const std::string& id) { return table_.cancel(id); }

int SweepJobs::running() const { return table_.running(); }

void SweepJobs::stop_all() { table_.stop_all(); }

}  // namespace bopbop::api
