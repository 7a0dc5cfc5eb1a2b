#pragma once
// The WebSocket messages of api.md: hello, state frames, and the announcements. A state frame
// is written by hand rather than through nlohmann: it is serialised 60 times a second, and
// six significant digits (micrometres, microradians) are all a viewer draws.
#include "engine/director.hpp"

#include <string>
#include <vector>

namespace bopbop::api {

constexpr int kProtocolVersion = 1;

class FrameWriter {
 public:
  explicit FrameWriter(const Model& model);
  /// {"type":"state", ...}: time, step, support foot, joint angles by name, world pose of every
  /// link by name, ZMP, centre of mass, pen, power (total and per joint), tipping.
  std::string state(const Frame& frame) const;

 private:
  std::vector<std::string> link_keys_;   // "\"pelvis\":" and so on, in Model::links order
  std::vector<std::string> joint_keys_;  // in the actuated order
};

/// {"type":"hello"}: protocol version, session id, rates, link and joint names, and the body's
/// revision (GET /api/body: a page drawing another revision draws another robot).
std::string hello_message(const Model& model, const DirectorRates& rates, const std::string& session_id,
                          long body_revision = 0);

}  // namespace bopbop::api
