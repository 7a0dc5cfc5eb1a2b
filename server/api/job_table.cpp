#include "job_table.hpp"

#include "http/message.hpp"

#include <algorithm>
#include <vector>

namespace bopbop::api {

const char* JobTable::Job::state_name() const {
  static const char* names[] = {"running", "done", "cancelled", "failed"};
  return names[static_cast<int>(state)];
}

double JobTable::Job::elapsed() const {
  const auto end = state == State::running ? Clock::now() : finished;
  return std::chrono::duration<double>(end - started).count();
}

JobTable::JobTable(Limits limits, std::function<void(std::string)> announce)
    : limits_(std::move(limits)), announce_(std::move(announce)) {}

JobTable::~JobTable() { stop_all(); }

std::string JobTable::start(const std::shared_ptr<Job>& job, std::function<bool()> work,
                            std::function<std::string(const Job&)> last_message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (count_running() >= limits_.running) {
    throw http::ApiError::busy(429, limits_.code,
                               "at most " + std::to_string(limits_.running) + " " + limits_.kind +
                                   "s run at once; wait for one to finish or DELETE it",
                               limits_.retry_after);
  }
  forget_old_jobs();
  job->id = next_id_++;
  jobs_[job->id] = job;
  Job* raw = job.get();  // the table keeps the job until its thread is joined
  job->thread = std::thread([this, raw, work = std::move(work), last_message = std::move(last_message)] {
    const bool succeeded = work();
    std::string message;
    {
      std::lock_guard<std::mutex> done(mutex_);
      raw->state = !succeeded ? State::failed : raw->cancel ? State::cancelled : State::done;
      raw->finished = Clock::now();
      if (last_message) message = last_message(*raw);
    }
    if (!message.empty() && announce_) announce_(std::move(message));
  });
  return std::to_string(job->id);
}

const JobTable::Job* JobTable::find(const std::string& id) const {
  for (const auto& [key, job] : jobs_)
    if (std::to_string(key) == id) return job.get();
  return nullptr;
}

bool JobTable::read(const std::string& id, const std::function<void(const Job&)>& read) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Job* job = find(id);
  if (job) read(*job);
  return job != nullptr;
}

void JobTable::for_each(const std::function<void(const Job&)>& read) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& entry : jobs_) read(*entry.second);
}

void JobTable::locked(const std::function<void()>& write) const {
  std::lock_guard<std::mutex> lock(mutex_);
  write();
}

bool JobTable::cancel(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Job* job = find(id);
  if (job) jobs_.at(job->id)->cancel = true;
  return job != nullptr;
}

int JobTable::running() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return count_running();
}

int JobTable::count_running() const {
  return static_cast<int>(
      std::count_if(jobs_.begin(), jobs_.end(), [](const auto& e) { return e.second->state == State::running; }));
}

void JobTable::forget_old_jobs() {
  std::size_t finished = jobs_.size() - static_cast<std::size_t>(count_running());
  for (auto it = jobs_.begin(); it != jobs_.end() && finished >= limits_.kept;) {
    if (it->second->state == State::running) {
      ++it;
      continue;
    }
    it->second->thread.join();  // finished: returns at once
    it = jobs_.erase(it);
    --finished;
  }
}

int JobTable::solver_threads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency() - 1)); }

void JobTable::stop_all() {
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
