#pragma once
// The channels BopBop offers to Foxglove (docs/foxglove.md): their ids, topics, schema names
// (Foxglove's own where one fits, so that its panels understand them) and JSON Schemas, all
// JSON-encoded. The same table serves a live session and a recording.
#include "engine/model.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace bopbop::api {

/// The channel ids (1, 2, ...), in the order they are advertised.
enum FoxgloveChannel : std::uint32_t {
  kRobotDescription = 1,    // /robot_description: the URDF (std_msgs/String), once
  kTransforms,              // /tf: foxglove.FrameTransforms, every frame
  kJointStates,             // /joint_states: foxglove.JointStates, every frame
  kPower,                   // /bopbop/power: per-joint and required power, every frame
  kGroundMarks,             // /bopbop/zmp: foxglove.SceneUpdate, every frame
  kGait,                    // /bopbop/gait: the walked gait and its summary, on change
  kEvents,                  // /bopbop/events: foxglove.Log of steps, pushes, tipping, resets
  kChannelCount = kEvents,  // the live endpoint's channels
  kState                    // /bopbop/state: the page's state frame, every frame; recordings only
};

/// One channel as advertised.
struct ChannelInfo {
  FoxgloveChannel id;
  std::string topic, schema_name;
  nlohmann::json schema;  // JSON Schema of its messages
  bool latched;           // its last message goes to every new subscriber (sent on change only)
};

/// Every channel, in id order, with its schema for `model`'s joints.
std::vector<ChannelInfo> foxglove_channels(const Model& model);

/// /bopbop/state, which a recording holds besides those: each frame as the page's stream sends
/// it (docs/api.md, WebSocket /ws `state`), so that the page replays exactly what it was sent.
ChannelInfo state_channel(const Model& model);

}  // namespace bopbop::api
