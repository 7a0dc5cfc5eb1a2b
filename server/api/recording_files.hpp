#pragma once
// The files of a recording, written frame by frame as the frames come (the live walk's ring, or
// `bopbop walk --record`): MCAP with the Foxglove channels (foxglove_channels.hpp) and their
// messages (foxglove_messages.hpp), the same bytes a Foxglove WebSocket client gets, and CSV, one
// row per frame. Every frame the Director made at the display rate is in both.
#include "foxglove_channels.hpp"
#include "foxglove_messages.hpp"
#include "frame_json.hpp"
#include "recording_store.hpp"
#include "walk_recorder.hpp"

#include "record/mcap_writer.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

namespace bopbop::api {

/// MCAP: /robot_description once, /bopbop/gait at the start and at each gait taken, /tf,
/// /joint_states, /bopbop/power, /bopbop/zmp and /bopbop/state (the page's frame, which it
/// replays) every frame, /bopbop/events as they happen.
/// Log and publish times are the recording's clock (ns): the first frame's simulated time, then
/// each frame's simulated advance (one display period across a reset, none while paused); the
/// messages' own timestamps are the walk's simulated time.
class McapRecordingWriter {
 public:
  /// Writes the header, schemas and channels for `model` to `out`; `urdf` is the robot's URDF
  /// text, `display_rate` the frames' rate (Hz). Every argument must outlive the writer.
  McapRecordingWriter(const Model& model, const std::string& urdf, double display_rate, std::ostream& out);
  /// The messages of `frame`, which follows the one added before it.
  void add(const RecordedFrame& frame);
  /// The summary and the footer: the file is complete. @throws std::ios_base::failure when `out` fails.
  void finish();

 private:
  void message(FoxgloveChannel channel, const std::string& payload);

  const std::string& urdf_;
  const double display_rate_;
  FoxgloveWriter messages_;
  FrameWriter states_;
  record::McapWriter mcap_;
  std::shared_ptr<const Solution> gait_;  // the last gait written
  std::uint64_t clock_ = 0;               // ns, the recording's clock at the current frame
  double last_time_ = 0.0;                // s, the previous frame's simulated time
  long frames_ = 0;
  std::array<std::uint32_t, kState + 1> sequence_{};  // per channel id: messages written
};

/// CSV: '#' lines saying what it is, then the columns of `bopbop solve --format csv` (in the
/// world frame here, the simulated time in t) and each link's pose (x, y, z in m, then the unit
/// quaternion qw, qx, qy, qz), one row per frame.
class CsvRecordingWriter {
 public:
  CsvRecordingWriter(const Model& model, double display_rate, std::ostream& out);
  void add(const RecordedFrame& frame);

 private:
  std::ostream& out_;
};

/// Each link's pose columns, ",LINK:x,LINK:y,LINK:z,LINK:qw,LINK:qx,LINK:qy,LINK:qz" (m, unit
/// quaternion), for the CSV of a recording and of `bopbop walk`.
void write_link_pose_columns(const Model& model, std::ostream& out);
/// `frame`'s values of those columns, each after a comma, at 10 significant digits (%.10g).
void write_link_poses(const Frame& frame, std::ostream& out);

/// A recording's two files in memory, MCAP and CSV. @throws ApiError 400 naming "frames" when it is empty.
RecordingFiles write_recording(const Recording& recording, const Model& model, const std::string& urdf,
                               double display_rate);

}  // namespace bopbop::api
