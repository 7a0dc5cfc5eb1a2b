#pragma once
// The REST API's background jobs (sweeps, searches for the cheapest gait): each on a thread of its
// own, a few at once (429 beyond), the last few finished ones kept (the oldest forgotten), each
// cancellable. A kind of job keeps its own record in a struct derived from JobTable::Job; the
// table keeps the ids, the states and the threads, under one mutex.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace bopbop::api {

class JobTable {
 public:
  using Clock = std::chrono::steady_clock;
  enum class State { running, done, cancelled, failed };

  /// What every job has. Fields other than `cancel` are written under the table's mutex.
  struct Job {
    virtual ~Job() = default;
    long id = 0;
    std::atomic<bool> cancel{false};  // asked to stop: the work looks at it between its units
    State state = State::running;
    Clock::time_point started = Clock::now(), finished{};
    std::thread thread;
    /// "running", "done", "cancelled" or "failed".
    const char* state_name() const;
    /// Seconds since the start, until the end once finished.
    double elapsed() const;
  };

  /// How many jobs of this kind run at once and are kept, and how a refusal words itself.
  struct Limits {
    std::string kind;  // "sweep", "optimization": in messages
    std::string code;  // the 429's code, "too_many_sweeps"
    int running = 2;
    std::size_t kept = 32;
    int retry_after = 2;  // s, the 429's Retry-After
  };

  /// `announce` gets the message a job's `last_message` makes when it ends (for the WebSocket).
  explicit JobTable(Limits limits, std::function<void(std::string)> announce = {});
  ~JobTable();  // cancels what runs and waits for it
  JobTable(const JobTable&) = delete;
  JobTable& operator=(const JobTable&) = delete;

  /// Numbers `job` and runs `work` on a thread of its own; then, under the mutex, marks the job
  /// failed when `work` returned false, else done (cancelled if asked to stop), and makes its
  /// `last_message`, announced outside the mutex. Returns the job's id.
  /// @throws http::ApiError 429 limits.code when limits.running jobs already run.
  std::string start(const std::shared_ptr<Job>& job, std::function<bool()> work,
                    std::function<std::string(const Job&)> last_message = {});
  /// Runs `read` on job `id` under the mutex; false (and no call) for an unknown id.
  bool read(const std::string& id, const std::function<void(const Job&)>& read) const;
  /// Runs `read` on every job kept, oldest first, under the mutex.
  void for_each(const std::function<void(const Job&)>& read) const;
  /// Runs `write` under the mutex: how a job's thread stores what handlers read.
  void locked(const std::function<void()>& write) const;
  /// Asks job `id` to stop; false for an unknown id.
  bool cancel(const std::string& id);
  /// Jobs running now.
  int running() const;
  /// Cancels every job and waits for them.
  void stop_all();
  /// The threads a job solves on: a core less than the machine has (at least one), so that the
  /// live walk keeps a core to itself.
  static int solver_threads();

 private:
  int count_running() const;                     // mutex_ held
  void forget_old_jobs();                        // mutex_ held
  const Job* find(const std::string& id) const;  // mutex_ held

  Limits limits_;
  std::function<void(std::string)> announce_;
  mutable std::mutex mutex_;
  std::map<long, std::shared_ptr<Job>> jobs_;  // by id, oldest first
  long next_id_ = 1;
};

}  // namespace bopbop::api
