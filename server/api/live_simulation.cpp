#include "live_simulation.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

namespace bopbop::api {

nlohmann::json solved_gait_json(const Solution& solution) {
  return {{"gait", gait_to_json(solution.gait)},
          {"summary", summary_to_json(solution.summary)},
          {"support_foot", side_name(solution.support)}};
}

LiveSimulation::LiveSimulation(const Robot& robot, std::shared_ptr<const Solution> gait, http::Broadcast& broadcast,
                               DirectorRates rates)
    : broadcast_(broadcast), director_(robot, gait, rates), writer_(robot.model), walked_(std::move(gait)) {}

LiveSimulation::~LiveSimulation() { stop(); }

void LiveSimulation::start() {
  loop_ = std::thread([this] {
    try {
      director_.run(stop_, [this](const Frame& frame) { on_frame(frame); });
    } catch (const std::exception& e) {
      // The walk is over but the server keeps answering: REST reports the last status.
      std::cerr << "bopbop serve: the live simulation stopped: " << e.what() << "\n";
      broadcast_.send_event(
          nlohmann::json{{"type", "error"}, {"code", "simulation_stopped"}, {"message", e.what()}}.dump());
    }
  });
}

void LiveSimulation::stop() {
  stop_ = true;
  if (loop_.joinable()) loop_.join();
}

void LiveSimulation::on_frame(const Frame& frame) {
  if (frame.step != last_step_) announce_if_taken(frame);
  // No client, no serialisation: the loop's cost does not depend on whether anyone watches.
  if (broadcast_.has_clients()) broadcast_.send_state(writer_.state(frame));
  if (frame_listener_) frame_listener_(frame);
}

// A new gait is taken only at a step boundary, so the status is looked at only there.
void LiveSimulation::announce_if_taken(const Frame& frame) {
  last_step_ = frame.step;
  const SimStatus status = director_.status();
  if (!status.gait || status.gait == walked_) return;
  walked_ = status.gait;
  nlohmann::json message = solved_gait_json(*walked_);
  message["type"] = "gait";
  message["status"] = "walking";
  message["step"] = frame.step;
  broadcast_.send_event(message.dump());
}

std::shared_ptr<const std::string> LiveSimulation::gait_body() const {
  const SimStatus status = director_.status();
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (cached_body_ && status.gait == cached_gait_ && status.next == cached_next_) return cached_body_;
  nlohmann::json body = solved_gait_json(*status.gait);
  body["pending"] = status.next ? solved_gait_json(*status.next) : nlohmann::json(nullptr);
  cached_gait_ = status.gait;
  cached_next_ = status.next;
  cached_body_ = std::make_shared<const std::string>(body.dump());
  return cached_body_;
}

}  // namespace bopbop::api
