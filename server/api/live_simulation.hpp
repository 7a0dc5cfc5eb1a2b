#pragma once
// The live walk the server hosts: the Director on a thread of its own running Director::run,
// each frame serialised once and handed to the broadcast. Network handlers only post commands
// to the Director's mailbox and read its status; nothing here runs inside a handler.
#include "engine/director.hpp"
#include "frame_json.hpp"
#include "http/broadcast.hpp"

#include <nlohmann/json_fwd.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace bopbop::api {

class LiveSimulation {
 public:
  /// The Director for `gait` (solved) on `robot` (which must outlive it), not yet running.
  /// @throws ParameterError for rates out of range or a gait it cannot walk (Director's).
  LiveSimulation(const Robot& robot, std::shared_ptr<const Solution> gait, http::Broadcast& broadcast,
                 DirectorRates rates = {});
  ~LiveSimulation();
  LiveSimulation(const LiveSimulation&) = delete;
  LiveSimulation& operator=(const LiveSimulation&) = delete;

  /// Also hands every frame to `listener`, on the loop's thread, after /ws has it (the Foxglove
  /// stream); set before start().
  void set_frame_listener(std::function<void(const Frame&)> listener) { frame_listener_ = std::move(listener); }

  void start();  ///< starts the loop's thread
  void stop();   ///< stops and joins the loop; idempotent

  /// To the Director's mailbox. @throws ParameterError naming the field of a bad value, MailboxFull.
  void post(Command command) { director_.post(std::move(command)); }
  SimStatus status() const { return director_.status(); }
  ProducerStats stats() const { return director_.stats(); }
  const DirectorRates& rates() const { return director_.rates(); }

  /// The body of GET /api/gait, serialised once per change of the walked or pending gait:
  /// that endpoint is the one scripts poll.
  std::shared_ptr<const std::string> gait_body() const;

 private:
  void on_frame(const Frame& frame);
  void announce_if_taken(const Frame& frame);

  http::Broadcast& broadcast_;
  std::function<void(const Frame&)> frame_listener_;
  Director director_;
  FrameWriter writer_;
  std::atomic<bool> stop_{false};
  std::thread loop_;

  long last_step_ = 0;                      // loop thread only
  std::shared_ptr<const Solution> walked_;  // loop thread only: the gait last announced as walked

  mutable std::mutex cache_mutex_;
  mutable std::shared_ptr<const Solution> cached_gait_, cached_next_;
  mutable std::shared_ptr<const std::string> cached_body_;
};

/// The JSON of a gait with its summary: {"gait": ..., "summary": ..., "support_foot": ...}.
nlohmann::json solved_gait_json(const Solution& solution);

}  // namespace bopbop::api
