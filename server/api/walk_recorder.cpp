#include "walk_recorder.hpp"

#include "http/message.hpp"

#include <algorithm>
#include <cmath>

namespace bopbop::api {

namespace {

// What a recording says of a gait (its parameters, summary and support foot), without the samples.
std::shared_ptr<const Solution> slim(const Solution& solution) {
  auto kept = std::make_shared<Solution>();
  kept->gait = solution.gait;
  kept->summary = solution.summary;
  kept->support = solution.support;
  return kept;
}

}  // namespace

WalkRecorder::WalkRecorder(double display_rate, std::size_t links)
    : display_rate_(display_rate),
      capacity_(static_cast<std::size_t>(std::ceil(kRingSeconds * display_rate))),
      ring_(capacity_) {
  for (RecordedFrame& slot : ring_) slot.frame.links.resize(links);
}

void WalkRecorder::clear(std::size_t links) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (name_)
    throw http::ApiError(
        409, "recording_running",
        "recording " + *name_ + " is running: stop it before the body changes, or it would hold two bodies");
  for (RecordedFrame& slot : ring_) slot.frame.links.resize(links);
  recorded_ = 0;
  walked_ = kept_ = nullptr;
  last_paused_ = last_tipping_ = false;
}

void WalkRecorder::record(const Frame& frame, const std::shared_ptr<const Solution>& gait,
                          const std::function<std::string()>& tipping_reason) {
  const bool repeated = frame.paused && last_paused_;
  const bool tips = frame.tipping && !last_tipping_;
  last_paused_ = frame.paused;
  last_tipping_ = frame.tipping;
  if (repeated) return;
  std::string reason = tips ? tipping_reason() : std::string();
  if (gait != walked_) {  // a gait change: the only time record() allocates
    walked_ = gait;
    kept_ = gait ? slim(*gait) : nullptr;
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  RecordedFrame& slot = ring_[static_cast<std::size_t>(recorded_) % capacity_];
  slot.frame = frame;  // the slot's vectors are reused: no allocation once the ring is full
  slot.gait = kept_;
  slot.tipping_reason = std::move(reason);
  ++recorded_;
}

Recording WalkRecorder::newest(std::size_t count) const {
  count = std::min({count, capacity_, static_cast<std::size_t>(recorded_)});
  Recording frames;
  frames.reserve(count);
  for (long i = recorded_ - static_cast<long>(count); i < recorded_; ++i)
    frames.push_back(ring_[static_cast<std::size_t>(i) % capacity_]);
  return frames;
}

Recording WalkRecorder::last(double seconds) const {
  const auto count = static_cast<std::size_t>(std::llround(std::clamp(seconds, 0.0, kRingSeconds) * display_rate_));
  const std::lock_guard<std::mutex> lock(mutex_);
  return newest(count);
}

void WalkRecorder::start(const std::string& name) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (name_) throw http::ApiError(409, "recording_running", "the recording '" + *name_ + "' is running; stop it first");
  name_ = name;
  started_at_ = recorded_;
}

std::pair<std::string, Recording> WalkRecorder::stop() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!name_) throw http::ApiError(409, "no_recording", "no recording is running; start one first");
  std::pair<std::string, Recording> taken{*name_, newest(static_cast<std::size_t>(recorded_ - started_at_))};
  name_.reset();
  return taken;
}

std::optional<WalkRecorder::Running> WalkRecorder::running() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!name_) return std::nullopt;
  return Running{*name_, recorded_ - started_at_};
}

}  // namespace bopbop::api
