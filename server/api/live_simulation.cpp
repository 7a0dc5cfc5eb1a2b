#include "live_simulation.hpp"

#include "engine/solution_io.hpp"
#include "http/message.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

namespace bopbop::api {

nlohmann::json fall_json(const Fall& f) {
  return {{"cause", cause_name(f.cause)}, {"foot", side_name(f.foot)}, {"edge", f.edge},
          {"direction", f.direction},     {"beyond", f.beyond},        {"time", f.time},
          {"message", f.message}};
}

nlohmann::json solved_gait_json(const Solution& solution) {
  return {{"gait", gait_to_json(solution.gait)},
          {"summary", summary_to_json(solution.summary)},
          {"support_foot", side_name(solution.support)}};
}

namespace {

// A command the Director dropped unanswered (its mailbox went with a change of body) leaves its
// promise broken: said as such, not as taken.
template <class T>
T taken_or_dropped(std::future<T>& future) {
  try {
    return future.get();
  } catch (const std::future_error&) {
    throw http::ApiError(409, "body_changed", "the body changed before the walk took this; send it again");
  }
}

}  // namespace

LiveSimulation::LiveSimulation(const std::shared_ptr<const Robot>& robot, std::shared_ptr<const Solution> gait,
                               http::Broadcast& broadcast, std::chrono::seconds auto_reset, DirectorRates rates)
    : broadcast_(broadcast),
      walk_(std::make_shared<Walk>(robot, gait, rates)),
      writer_(robot->model),
      recorder_(walk_->director.rates().display, robot->model.links.size()),
      walked_(std::move(gait)),
      auto_reset_(auto_reset) {}

LiveSimulation::~LiveSimulation() { stop(); }

void LiveSimulation::start() {
  stop_ = false;
  loop_ = std::thread([this, walk = walk()] {
    try {
      walk->director.run(stop_, [this](const Frame& frame) { on_frame(frame); });
    } catch (const std::exception& e) {
      // The walk is over but the server keeps answering: REST reports the last status.
      std::cerr << "bopbop serve: the live simulation stopped: " << e.what() << "\n";
      broadcast_.send_event(
          nlohmann::json{{"type", "error"}, {"code", "simulation_stopped"}, {"message", e.what()}}.dump());
    }
  });
}

void LiveSimulation::halt() {
  stop_ = true;
  if (loop_.joinable()) loop_.join();
}

void LiveSimulation::stop() {
  std::lock_guard<std::mutex> lock(loop_mutex_);
  finished_ = true;
  halt();
}

void LiveSimulation::change_body(const std::shared_ptr<const Robot>& robot, std::shared_ptr<const Solution> gait,
                                 const std::function<void()>& while_stopped) {
  auto next = std::make_shared<Walk>(robot, gait, rates());  // throws before anything stops
  std::lock_guard<std::mutex> lock(loop_mutex_);
  if (finished_) throw http::ApiError(409, "stopping", "the server is stopping");
  const bool running = loop_.joinable();
  halt();
  try {
    recorder_.clear(robot->model.links.size());
  } catch (...) {
    if (running) start();
    throw;
  }
  while_stopped();
  writer_ = FrameWriter(robot->model);
  walked_ = std::move(gait);
  last_step_ = 0;
  last_walk_ = WalkState::walking;
  unwatched_since_ = 0;
  std::atomic_store(&walk_, std::move(next));  // the walk before goes with its last holder
  if (running) start();
}

void LiveSimulation::on_frame(const Frame& frame) {
  if (frame.step != last_step_) announce_if_taken(frame);
  if (frame.walk != last_walk_) {
    if (last_walk_ == WalkState::walking) announce_fall();
    last_walk_ = frame.walk;
  }
  reset_when_unwatched(frame);
  recorder_.record(frame, walked_, [this] { return status().tipping_reason; });
  // No client, no serialisation: the loop's cost does not depend on whether anyone watches.
  if (broadcast_.has_clients()) broadcast_.send_state(writer_.state(frame));
  if (frame_listener_) frame_listener_(frame);
}

// A new gait is taken only at a step boundary, so the status is looked at only there.
void LiveSimulation::announce_if_taken(const Frame& frame) {
  last_step_ = frame.step;
  const SimStatus status = this->status();
  if (!status.gait || status.gait == walked_) return;
  walked_ = status.gait;
  nlohmann::json message = solved_gait_json(*walked_);
  message["type"] = "gait";
  message["status"] = "walking";
  message["step"] = frame.step;
  message["steps_left"] = status.plan_steps;  // 0: the change has arrived; more: a gait on the way
  broadcast_.send_event(message.dump());
}

void LiveSimulation::announce_fall() {
  const SimStatus status = this->status();
  if (!status.fall) return;
  nlohmann::json message = fall_json(*status.fall);
  message["type"] = "fall";
  broadcast_.send_event(message.dump());
}

// A fallen walk nobody watches resets itself after auto_reset_, so that the next visitor finds
// BopBop walking. The count starts when the walk has fallen and no client is connected.
void LiveSimulation::reset_when_unwatched(const Frame& frame) {
  using Clock = std::chrono::steady_clock;
  if (frame.walk == WalkState::walking || broadcast_.has_clients()) {
    unwatched_since_ = 0;
    return;
  }
  const Clock::rep now = Clock::now().time_since_epoch().count();
  if (unwatched_since_ == 0) unwatched_since_ = now;
  if (Clock::duration(now - unwatched_since_) < auto_reset_) return;
  unwatched_since_ = 0;
  Command reset;
  reset.kind = Command::reset;
  walk()->director.post(reset);
}

std::optional<double> LiveSimulation::auto_reset_in() const {
  using Clock = std::chrono::steady_clock;
  const Clock::rep since = unwatched_since_.load();
  if (since == 0) return std::nullopt;
  const Clock::duration left = auto_reset_ - Clock::duration(Clock::now().time_since_epoch().count() - since);
  return std::max(0.0, std::chrono::duration<double>(left).count());
}

namespace {

void check_body(const std::shared_ptr<const Robot>& walked, const Robot* on) {
  if (on && walked.get() != on)
    throw http::ApiError(409, "body_changed", "the body changed while this was made for the one before; send it again");
}

}  // namespace

void LiveSimulation::post(Command command, const Robot* on) {
  const std::shared_ptr<Walk> walk = this->walk();
  check_body(walk->robot, on);
  walk->director.post(std::move(command));
}

void LiveSimulation::apply(Command command, std::string announcement, const Robot* on) {
  auto taken = std::make_shared<std::promise<void>>();
  std::future<void> done = taken->get_future();
  command.taken = [this, taken, announcement = std::move(announcement)] {
    if (!announcement.empty()) broadcast_.send_event(announcement);
    taken->set_value();
  };
  post(std::move(command), on);  // the walk not held while waiting: a change of body drops it
  if (done.wait_for(kTakeWithin) != std::future_status::ready)
    throw std::runtime_error("the live loop did not take the command within " + std::to_string(kTakeWithin.count()) +
                             " s");
  taken_or_dropped(done);
}

Snapshot LiveSimulation::snapshot(const Robot* on) {
  Command command;
  command.kind = Command::snapshot;
  command.snapshot_of = std::make_shared<std::promise<Snapshot>>();
  std::future<Snapshot> future = command.snapshot_of->get_future();
  post(std::move(command), on);
  if (future.wait_for(std::chrono::seconds(1)) != std::future_status::ready)
    throw std::runtime_error("the live loop did not take a snapshot within a second");
  return taken_or_dropped(future);
}

std::shared_ptr<const std::string> LiveSimulation::gait_body() const {
  const SimStatus status = this->status();
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (cached_body_ && status.gait == cached_gait_ && status.next == cached_next_ && status.plan_steps == cached_steps_)
    return cached_body_;
  nlohmann::json body = solved_gait_json(*status.gait);
  body["pending"] = status.next ? solved_gait_json(*status.next) : nlohmann::json(nullptr);
  if (status.next) body["pending"]["steps"] = status.plan_steps;
  cached_gait_ = status.gait;
  cached_next_ = status.next;
  cached_steps_ = status.plan_steps;
  cached_body_ = std::make_shared<const std::string>(body.dump());
  return cached_body_;
}

}  // namespace bopbop::api
