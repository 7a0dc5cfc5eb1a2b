#pragma once
// The messages of the Foxglove channels (foxglove_channels.hpp), made from the Director's frames:
// the same builders serve a live session and a recording, so both look the same in Foxglove.
// JSON written by hand (json_appender.hpp) at the display rate; each builder returns one payload.
// World frame: x forward, y left, z up; times are simulated time in ns.
#include "engine/director.hpp"
#include "engine/solution.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace bopbop::api {

/// Simulated time `seconds` as Foxglove's ns (0 for a negative or non-finite time).
std::uint64_t foxglove_time(double seconds);

/// Something that happened in the walk, found by comparing a frame with the one before it.
struct WalkEvent {
  enum Kind { step, push, tipping, reset, gait, pause, resume, control, mismatch, noise } kind = step;
  static constexpr std::size_t kKinds = noise + 1;  // the tables of names and levels have one entry each
  std::string message;
};

/// The per-frame builders. Frames must come in the order the Director makes them.
class FoxgloveWriter {
 public:
  /// For `model`'s links and joints (the frames must be of the same model).
  explicit FoxgloveWriter(const Model& model);

  /// foxglove.FrameTransforms: each link in its URDF parent (the pelvis in "world"), so that the
  /// URDF's own tree and these transforms agree.
  std::string transforms(const Frame& frame) const;
  /// foxglove.JointStates: position (rad), velocity (rad/s), acceleration (rad/s^2), effort (N m).
  std::string joint_states(const Frame& frame) const;
  /// bopbop.Power: total (W, sum |P_i qd_i|) and each joint's P_i qd_i (W).
  std::string power(const Frame& frame) const;
  /// foxglove.SceneUpdate: the ZMP, the centre of mass on the ground, the support sole, a push
  /// while it acts, and the pen's trail (one entity per quarter second, each kept 30 s). Call it for every
  /// frame, wanted or not: the trail is made of them. After a reset every entity is deleted.
  const std::string& ground_marks(const Frame& frame);
  /// The events between the previous frame and `frame` (steps, a push starting, tipping, reset,
  /// pause and resume);
  /// `tipping_reason` is asked only when the walk has just stopped.
  const std::vector<WalkEvent>& events(const Frame& frame, const std::function<std::string()>& tipping_reason);

  /// std_msgs/String of the URDF text.
  static std::string robot_description(const std::string& urdf);
  /// bopbop.Gait: `gait` walked from `step` on (GET /api/gait's shape).
  static std::string gait(const Solution& gait, long step, double time);
  /// The event of `gait` taken at a step boundary.
  static WalkEvent gait_taken(const Solution& gait);
  /// foxglove.Log of `event` at `frame`'s time.
  static std::string event(const WalkEvent& event, const Frame& frame);

  /// Seconds of pen trail per SceneUpdate entity, and how long each is kept (s).
  /// A quarter of a second: every frame sends its entity whole, 7.5 points on average.
  static constexpr double kTrailChunk = 0.25, kTrailKept = 30.0;

 private:
  void extend_trail(const Frame& frame);

  const Model& model_;
  std::vector<std::string> link_names_, joint_names_, joint_keys_;  // quoted: "\"pelvis\"", "\"pelvis\":"
  std::vector<int> parent_;                                         // each link's URDF parent link, -1 for the root
  const std::string zmp_tail_, com_tail_, sole_tail_;               // their size and colour, written once
  // The trail's current chunk (world, m) and the state events compare with: Director thread only.
  std::vector<std::array<double, 3>> trail_;
  long chunk_ = -1, marks_index_ = -1;  // the trail's chunk, and the frame index it last saw
  bool deleted_ = false;
  std::string marks_;
  std::vector<WalkEvent> events_;
  long last_index_ = -1, last_step_ = 0;  // of the previous frame (-1: none yet)
  bool last_tipping_ = false, last_pushed_ = false, last_paused_ = false;
  std::shared_ptr<const ModelMismatch> last_mismatch_;
  std::shared_ptr<const ControllerSettings> last_controller_;
  std::shared_ptr<const SensorNoise> last_noise_;
};

}  // namespace bopbop::api
