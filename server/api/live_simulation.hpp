#pragma once
// The live walk the server hosts: the Director on a thread of its own running Director::run,
// each frame serialised once and handed to the broadcast. Network handlers only post commands
// to the Director's mailbox and read its status; nothing here runs inside a handler.
#include "engine/director.hpp"
#include "frame_json.hpp"
#include "http/broadcast.hpp"
#include "walk_recorder.hpp"

#include <nlohmann/json_fwd.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace bopbop::api {

class LiveSimulation {
 public:
  /// How long a fallen walk waits with no client before it resets itself, by default.
  static constexpr std::chrono::seconds kAutoReset{10};

  /// The Director for `gait` (solved) on `robot`, not yet running; a fallen walk nobody watches
  /// for `auto_reset` resets itself.
  /// @throws ParameterError for rates out of range or a gait it cannot walk (Director's).
  LiveSimulation(const std::shared_ptr<const Robot>& robot, std::shared_ptr<const Solution> gait,
                 http::Broadcast& broadcast, std::chrono::seconds auto_reset = kAutoReset, DirectorRates rates = {});
  ~LiveSimulation();
  LiveSimulation(const LiveSimulation&) = delete;
  LiveSimulation& operator=(const LiveSimulation&) = delete;

  /// Also hands every frame to `listener`, on the loop's thread, after /ws has it (the Foxglove
  /// stream); set before start().
  void set_frame_listener(std::function<void(const Frame&)> listener) { frame_listener_ = std::move(listener); }

  void start();  ///< starts the loop's thread
  void stop();   ///< stops and joins the loop for good; idempotent

  /// A new body: the loop stops, `while_stopped` runs (what else follows the body, while no frame
  /// is made), and a new Director walks `gait` (solved on `robot`) from the start; commands posted
  /// to the one before and not yet taken are dropped (apply() says so). Any thread but the loop's.
  /// @throws ApiError 409 while a recording runs or once stopped for good, ParameterError for a gait
  ///   the Director cannot walk; the walk before goes on unchanged.
  void change_body(const std::shared_ptr<const Robot>& robot, std::shared_ptr<const Solution> gait,
                   const std::function<void()>& while_stopped);

  /// To the Director's mailbox; `on`, when given, the body the command was made for (a model
  /// error is made from the body's model), as apply()'s.
  /// @throws ParameterError naming the field of a bad value, MailboxFull, ApiError 409 body_changed.
  void post(Command command, const Robot* on = nullptr);
  /// post(), then waits until the loop has taken the command and status() shows it (a tick, a
  /// display period at most behind the mailbox's other commands): what a worker answering a
  /// change calls, so that its client's next read sees the change. `announcement`, if not empty,
  /// is sent to every /ws client from the loop's thread in the tick that took the command: before
  /// any step boundary the command leads to announces a gait taken (sent from the worker after
  /// apply() returned, a loaded machine could put it after them: a stale "on its way").
  /// @throws what post() throws; std::runtime_error when the loop does not take it within kTakeWithin;
  ///   ApiError 409 body_changed when a change of body dropped it.
  /// `on`, when given, is the body the command was made for: a walk on another is refused (409
  /// body_changed) rather than given a gait solved for someone else.
  void apply(Command command, std::string announcement = "", const Robot* on = nullptr);
  /// How long apply() waits for the loop.
  static constexpr std::chrono::seconds kTakeWithin{5};
  SimStatus status() const { return walk()->director.status(); }
  /// The ring of the last frames and the running recording (walk_recorder.hpp).
  WalkRecorder& recorder() { return recorder_; }
  ProducerStats stats() const { return walk()->director.stats(); }
  DirectorRates rates() const { return walk()->director.rates(); }

  /// A copy of the walk, taken by the loop between two ticks (a planned gait change tries itself
  /// ahead on it). @throws std::runtime_error when the loop does not answer within a second,
  ///   ApiError 409 body_changed when a change of body dropped the request.
  Snapshot snapshot(const Robot* on = nullptr);
  /// The body walked now.
  std::shared_ptr<const Robot> robot() const { return walk()->robot; }

  /// The body of GET /api/gait, serialised once per change of the walked or pending gait:
  /// that endpoint is the one scripts poll.
  std::shared_ptr<const std::string> gait_body() const;

  /// Seconds until a fallen walk that no client watches resets itself (auto_reset after the last
  /// client left or the fall, whichever is later); none while it walks or someone watches.
  std::optional<double> auto_reset_in() const;

 private:
  // The Director and the robot it walks, which must outlive it: a reader holding the walk (a
  // status() on another thread) keeps both alive through a change of body.
  struct Walk {
    Walk(std::shared_ptr<const Robot> r, std::shared_ptr<const Solution> gait, const DirectorRates& rates)
        : robot(std::move(r)), director(*robot, std::move(gait), rates) {}
    std::shared_ptr<const Robot> robot;
    Director director;
  };
  std::shared_ptr<Walk> walk() const { return std::atomic_load(&walk_); }
  void halt();  // stops and joins the loop's thread
  void on_frame(const Frame& frame);
  void announce_if_taken(const Frame& frame);
  void announce_fall();
  void reset_when_unwatched(const Frame& frame);

  http::Broadcast& broadcast_;
  std::function<void(const Frame&)> frame_listener_;
  std::shared_ptr<Walk> walk_;  // std::atomic_load / atomic_store: swapped by change_body
  FrameWriter writer_;          // the loop thread, or change_body while the loop is stopped
  WalkRecorder recorder_;
  std::atomic<bool> stop_{false};
  std::thread loop_;
  std::mutex loop_mutex_;  // start, stop and change_body
  bool finished_ = false;  // stop() was called: no change of body starts the loop again

  long last_step_ = 0;                        // loop thread only
  std::shared_ptr<const Solution> walked_;    // loop thread only: the gait last announced as walked
  WalkState last_walk_ = WalkState::walking;  // loop thread only
  const std::chrono::seconds auto_reset_;
  // Since when a fallen walk has had no client (steady clock's count; 0: not counting).
  std::atomic<std::chrono::steady_clock::rep> unwatched_since_{0};

  mutable std::mutex cache_mutex_;
  mutable std::shared_ptr<const Solution> cached_gait_, cached_next_;
  mutable int cached_steps_ = 0;
  mutable std::shared_ptr<const std::string> cached_body_;
};

/// The JSON of a gait with its summary: {"gait": ..., "summary": ..., "support_foot": ...}.
nlohmann::json solved_gait_json(const Solution& solution);
/// The JSON of a fall (docs/api.md, GET /api/sim): cause, foot, edge, direction, beyond (m), time (s), message.
nlohmann::json fall_json(const Fall& fall);

}  // namespace bopbop::api
