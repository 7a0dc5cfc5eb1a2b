#pragma once
// The live walk's recorder: a ring of the last frames the Director made, each with the gait it
// walked, filled on the Director's thread at the display rate; a recording is taken from it
// (the last N seconds, or from a start to a stop) on another thread. Bounded: the ring holds
// kRingSeconds of display frames (docs/api.md, "Recordings"), about 1.2 KB a frame.
#include "engine/director.hpp"

#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace bopbop::api {

/// One recorded frame and what the frame alone does not say.
struct RecordedFrame {
  Frame frame;
  std::shared_ptr<const Solution> gait;  // the gait walked at this frame: its parameters, summary and support foot only
  std::string tipping_reason;            // why it tips, on the frame the walk stopped ("" otherwise)
};

/// Frames in the order the Director made them.
using Recording = std::vector<RecordedFrame>;

class WalkRecorder {
 public:
  /// Display seconds (frames / display rate) the ring holds: 120 s is 7200 frames at 60 Hz.
  static constexpr double kRingSeconds = 120.0;

  /// A ring of kRingSeconds × `display_rate` (Hz) frames of `links` link poses each, allocated
  /// and written here, so that its memory is taken at the start and record() allocates nothing.
  WalkRecorder(double display_rate, std::size_t links);

  /// The Director's thread, every frame. While paused only the first paused frame is kept (the
  /// others repeat it). `tipping_reason` is asked only when the walk has just stopped.
  void record(const Frame& frame, const std::shared_ptr<const Solution>& gait,
              const std::function<std::string()>& tipping_reason);

  /// Forgets every frame, for a body of `links` links (a change of body: the frames before it are
  /// another robot's). @throws ApiError 409 while a recording runs, which would mix two bodies.
  void clear(std::size_t links);

  /// The last `seconds` (display seconds, at most kRingSeconds) of frames. Any thread.
  Recording last(double seconds) const;

  /// Starts a recording under `name`. @throws ApiError 409 when one is already running.
  void start(const std::string& name);
  /// The frames since start() (the last kRingSeconds of them if more), and the name it was
  /// started under; the recording is over. @throws ApiError 409 when none runs.
  std::pair<std::string, Recording> stop();

  /// The running recording: its name and frames so far; nothing when none runs.
  struct Running {
    std::string name;
    long frames;
  };
  std::optional<Running> running() const;
  double display_rate() const { return display_rate_; }
  std::size_t capacity() const { return capacity_; }

 private:
  Recording newest(std::size_t count) const;  // mutex_ held

  const double display_rate_;
  const std::size_t capacity_;
  mutable std::mutex mutex_;         // the Director's record() against a reader's copy
  std::vector<RecordedFrame> ring_;  // capacity_ slots
  long recorded_ = 0;  // frames recorded since the start; ring_[(recorded_ - 1) % capacity_] is the newest
  bool last_paused_ = false, last_tipping_ = false;
  // The gait record() was last given, and the copy of it the ring keeps: without its samples, so
  // that the gaits of 120 s of changes cost kilobytes, not the solved steps' samples.
  std::shared_ptr<const Solution> walked_, kept_;
  std::optional<std::string> name_;  // of the running recording
  long started_at_ = 0;              // recorded_ when it started
};

}  // namespace bopbop::api
