#include "frame_json.hpp"

#include "json_appender.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

FrameWriter::FrameWriter(const Model& model) {
  for (const Link& link : model.links) link_keys_.push_back(quoted_key(link.name));
  for (const Joint& joint : model.joints) joint_keys_.push_back(quoted_key(joint.name));
}

std::string FrameWriter::state(const Frame& f) const {
  std::string out;
  out.reserve(2048);
  JsonAppender json(out);
  json.raw("{\"type\":\"state\",\"index\":").integer(f.index);
  json.raw(",\"time\":").number(f.time, 9);
  json.raw(",\"step\":").integer(f.step);
  json.raw(",\"support_foot\":\"").raw(side_name(f.support)).raw("\"");
  json.raw(",\"paused\":").boolean(f.paused);
  json.raw(",\"speed\":").number(f.speed);
  json.raw(",\"walk\":\"").raw(walk_state_name(f.walk)).raw("\"");
  json.raw(",\"tipping\":").boolean(f.tipping);
  json.raw(",\"controller\":\"").raw(f.controller ? "external" : "built-in").raw("\"");
  json.raw(",\"controller_misses\":").integer(f.controller_misses);
  json.raw(",\"q\":").by_name(joint_keys_, f.q);
  json.raw(",\"qd\":").by_name(joint_keys_, f.qd);
  json.raw(",\"torque\":").by_name(joint_keys_, f.torque);
  json.raw(",\"links\":{");
  for (std::size_t i = 0; i < f.links.size() && i < link_keys_.size(); ++i) {
    if (i) json.raw(",");
    json.raw(link_keys_[i]).raw("{\"position\":").array(f.links[i].position);
    json.raw(",\"orientation\":").array(f.links[i].orientation).raw("}");
  }
  json.raw("},\"zmp\":").array(f.zmp);
  json.raw(",\"com\":").array(f.com);
  json.raw(",\"pen\":").array(f.pen);
  json.raw(",\"push\":").array(f.push);
  json.raw(",\"power\":").number(f.power);
  json.raw(",\"joint_power\":").by_name(joint_keys_, f.joint_power);
  json.raw("}");
  return out;
}

std::string hello_message(const Model& model, const DirectorRates& rates, const std::string& session_id,
                          long body_revision) {
  nlohmann::json links = nlohmann::json::array(), joints = nlohmann::json::array();
  for (const Link& link : model.links) links.push_back(link.name);
  for (const Joint& joint : model.joints) joints.push_back(joint.name);
  return nlohmann::json{{"type", "hello"},
                        {"protocol", kProtocolVersion},
                        {"session", session_id},
                        {"version", BOPBOP_VERSION},
                        {"rates", {{"display", rates.display}, {"motion", rates.motion}, {"world", rates.world}}},
                        {"links", links},
                        {"joints", joints},
                        {"body", body_revision},
                        {"frame", "world"}}
      .dump();
}

}  // namespace bopbop::api
