#include "sweep_jobs.hpp"

#include "engine/solution_io.hpp"
#include "http/message.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>
#include <thread>

namespace bopbop::api {

using Clock = std::chrono::steady_clock;

struct SweepJobs::Job {
  long id = 0;
  std::string parameter;
  std::vector<GaitParameters> grid;
  std::atomic<bool> cancel{false};
  std::atomic<int> done{0};
  // Written by the job's thread, read by handlers: guarded by SweepJobs::mutex_.
  enum class State { running, done, cancelled } state = State::running;
  std::vector<study::SweepResult> results;
  Clock::time_point started = Clock::now(), finished{};
  // Progress messages: at most one per kAnnounceInterval, and always the last.
  std::mutex announce_mutex;
  Clock::time_point last_announce{};
  std::thread thread;
};

namespace {

constexpr auto kAnnounceInterval = std::chrono::milliseconds(100);
// A sweep at its point cap solves in about a second on two cores: a refused client may try again after this.
constexpr int kSweepRetryAfter = 2;

const char* state_name(int state) {
  static const char* names[] = {"running", "done", "cancelled"};
  return names[state];
}

// A point that a cancel stopped before it was solved.
bool skipped(const study::SweepResult& r) { return !r.solution && r.error_code.empty(); }

std::string csv_quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

nlohmann::json result_json(const study::SweepResult& r) {
  nlohmann::json item = {{"gait", gait_to_json(r.gait)}};
  if (r.solution)
    item["summary"] = summary_to_json(r.solution->summary);
  else
    item["error"] = {{"code", r.error_code}, {"message", r.error_message}};
  return item;
}

// A worker per core less one, so that the live walk keeps a core to itself.
int sweep_threads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency() - 1)); }

}  // namespace

SweepJobs::SweepJobs(const Robot& robot, const ApiLimits& limits, std::function<void(std::string)> announce)
    : robot_(robot), limits_(limits), announce_(std::move(announce)) {}

SweepJobs::~SweepJobs() { stop_all(); }

std::string SweepJobs::start(const std::string& parameter, const std::vector<GaitParameters>& grid) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (count_running() >= limits_.sweeps_running) {
    std::ostringstream out;
    out << "at most " << limits_.sweeps_running << " sweeps run at once; wait for one to finish or DELETE it";
    throw http::ApiError::busy(429, "too_many_sweeps", out.str(), kSweepRetryAfter);
  }
  forget_old_jobs();
  auto job = std::make_shared<Job>();
  job->id = next_id_++;
  job->parameter = parameter;
  job->grid = grid;
  jobs_[job->id] = job;
  job->thread = std::thread([this, job] { run(job); });
  return std::to_string(job->id);
}

void SweepJobs::run(const std::shared_ptr<Job>& job) {
  study::SweepOptions options;
  options.threads = sweep_threads();
  options.cancel = &job->cancel;
  options.progress = [this, &job](int done, int total) { progress(*job, done, total); };
  std::vector<study::SweepResult> results = study::run_sweep(robot_, job->grid, options);
  nlohmann::json message;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job->results = std::move(results);
    job->state = job->cancel ? Job::State::cancelled : Job::State::done;
    job->finished = Clock::now();
    message = progress_json(*job);
  }
  message["type"] = "sweep";
  announce_(message.dump());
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

nlohmann::json SweepJobs::progress_json(const Job& job) const {
  const auto end = job.state == Job::State::running ? Clock::now() : job.finished;
  return {{"id", std::to_string(job.id)}, {"state", state_name(static_cast<int>(job.state))},
          {"parameter", job.parameter},   {"done", job.done.load()},
          {"total", job.grid.size()},     {"elapsed", std::chrono::duration<double>(end - job.started).count()}};
}

std::optional<nlohmann::json> SweepJobs::describe(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [key, job] : jobs_) {
    if (std::to_string(key) != id) continue;
    nlohmann::json body = progress_json(*job);
    if (job->state != Job::State::running) {
      nlohmann::json results = nlohmann::json::array();
      for (const study::SweepResult& r : job->results)
        if (!skipped(r)) results.push_back(result_json(r));
      body["results"] = results;
    }
    return body;
  }
  return std::nullopt;
}

std::optional<std::string> SweepJobs::results_csv(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [key, job] : jobs_) {
    if (std::to_string(key) != id || job->state == Job::State::running) continue;
    std::ostringstream out;
    out << "step_period,step_length,converged";
    for (const char* field : kSummaryFields) out << "," << field;
    out << ",error\n";
    for (const study::SweepResult& r : job->results) {
      if (skipped(r)) continue;
      out << r.gait.step_period << "," << r.gait.step_length << "," << (r.solution ? "true" : "false") << ",";
      if (r.solution) {
        write_summary_csv_row(r.solution->summary, out);
        out << ",\n";
      } else {
        out << std::string(kSummaryFields.size(), ',') << csv_quoted(r.error_message) << "\n";
      }
    }
    return out.str();
  }
  return std::nullopt;
}

nlohmann::json SweepJobs::list() const {
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json jobs = nlohmann::json::array();
  for (const auto& entry : jobs_) jobs.push_back(progress_json(*entry.second));
  return {{"sweeps", jobs}};
}

bool SweepJobs::cancel(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [key, job] : jobs_) {
    if (std::to_string(key) != id) continue;
    job->cancel = true;
    return true;
  }
  return false;
}

int SweepJobs::running() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return count_running();
}

int SweepJobs::count_running() const {
  return static_cast<int>(
      std::count_if(jobs_.begin(), jobs_.end(), [](const auto& e) { return e.second->state == Job::State::running; }));
}

void SweepJobs::forget_old_jobs() {
  std::size_t finished = jobs_.size() - static_cast<std::size_t>(count_running());
  for (auto it = jobs_.begin(); it != jobs_.end() && finished >= limits_.sweeps_kept;) {
    if (it->second->state == Job::State::running) {
      ++it;
      continue;
    }
    it->second->thread.join();  // finished: returns at once
    it = jobs_.erase(it);
    --finished;
  }
}

void SweepJobs::stop_all() {
  std::vector<std::shared_ptr<Job>> jobs;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& entry : jobs_) {
      entry.second->cancel = true;
      jobs.push_back(entry.second);
    }
  }
  for (const auto& job : jobs)
    if (job->thread.joinable()) job->thread.join();
}

}  // namespace bopbop::api
