#include "foxglove_messages.hpp"

#include "json_appender.hpp"
#include "live_simulation.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <iterator>
#include <sstream>

namespace bopbop::api {

namespace {

// Colours of the marks (r, g, b, a), as the web page draws them.
constexpr std::array<double, 4> kZmpColour{0.90, 0.20, 0.20, 1.0}, kComColour{0.20, 0.70, 0.30, 1.0},
    kSoleColour{0.30, 0.50, 0.90, 0.35}, kPenColour{0.95, 0.65, 0.10, 1.0}, kPushColour{0.85, 0.10, 0.85, 1.0};
constexpr double kMarkDiameter = 0.02;    // m, the ZMP's and the CoM's spheres
constexpr double kSoleThickness = 0.002;  // m, the support sole's box
constexpr double kPenThickness = 0.004;   // m, the trail's line
constexpr double kPushScale = 0.005;      // m of arrow per N

Eigen::Quaterniond orientation_of(const LinkPose& p) {
  return Eigen::Quaterniond(p.orientation[0], p.orientation[1], p.orientation[2], p.orientation[3]).normalized();
}

Vec3 position_of(const LinkPose& p) { return Vec3(p.position[0], p.position[1], p.position[2]); }

Pose pose_of(const LinkPose& p) {
  Pose pose = Pose::Identity();
  pose.translation() = position_of(p);
  pose.linear() = orientation_of(p).toRotationMatrix();
  return pose;
}

void append_pose(JsonAppender& json, const Pose& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Vec3& t = pose.translation();
  json.raw("{\"position\":").xyz({t.x(), t.y(), t.z()});
  json.raw(",\"orientation\":{\"x\":").number(q.x()).raw(",\"y\":").number(q.y());
  json.raw(",\"z\":").number(q.z()).raw(",\"w\":").number(q.w()).raw("}}");
}

void append_colour(JsonAppender& json, const std::array<double, 4>& c) {
  json.raw("{\"r\":").number(c[0]).raw(",\"g\":").number(c[1]).raw(",\"b\":").number(c[2]);
  json.raw(",\"a\":").number(c[3]).raw("}");
}

// What follows a sphere's or a box's pose, its size and colour: the same every frame, so written once.
std::string solid_tail(const std::array<double, 3>& size, const std::array<double, 4>& colour) {
  std::string tail;
  JsonAppender json(tail);
  json.raw(",\"size\":").xyz(size).raw(",\"color\":");
  append_colour(json, colour);
  json.raw("}");
  return tail;
}

// A sphere or a box at `pose`; `tail` its solid_tail.
void append_solid(JsonAppender& json, const Pose& pose, const std::string& tail) {
  json.raw("{\"pose\":");
  append_pose(json, pose);
  json.raw(tail);
}

Pose at(const std::array<double, 3>& p) {
  Pose pose = Pose::Identity();
  pose.translation() = Vec3(p[0], p[1], p[2]);
  return pose;
}

// {"sec", "nsec"} of simulated time `seconds`.
nlohmann::json time_json(double seconds) {
  const std::uint64_t ns = foxglove_time(seconds);
  return {{"sec", ns / 1000000000u}, {"nsec", ns % 1000000000u}};
}

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// The arrow of a push: from the trunk's mass centre's side, pointing along the force.
void append_push(JsonAppender& json, const Frame& f, const Pose& trunk) {
  const Vec3 force(f.push[0], f.push[1], f.push[2]);
  const double length = kPushScale * force.norm();
  Pose pose = Pose::Identity();
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitX(), force).toRotationMatrix();
  pose.translation() = trunk.translation() - force.normalized() * length;
  json.raw("{\"pose\":");
  append_pose(json, pose);
  json.raw(",\"shaft_length\":").number(0.8 * length).raw(",\"shaft_diameter\":").number(0.01);
  json.raw(",\"head_length\":").number(0.2 * length).raw(",\"head_diameter\":").number(0.025).raw(",\"color\":");
  append_colour(json, kPushColour);
  json.raw("}");
}

void append_entity_head(JsonAppender& json, std::uint64_t time, const char* id, long chunk, double lifetime) {
  json.raw("{\"timestamp\":").time(time).raw(",\"frame_id\":\"world\",\"id\":\"").raw(id);
  if (chunk >= 0) json.integer(chunk);
  json.raw("\",\"lifetime\":").time(foxglove_time(lifetime)).raw(",\"frame_locked\":false");
}

}  // namespace

std::uint64_t foxglove_time(double seconds) {
  return std::isfinite(seconds) && seconds > 0.0 ? static_cast<std::uint64_t>(std::llround(seconds * 1e9)) : 0;
}

FoxgloveWriter::FoxgloveWriter(const Model& model)
    : model_(model),
      parent_(model.links.size(), -1),
      zmp_tail_(solid_tail({kMarkDiameter, kMarkDiameter, kMarkDiameter}, kZmpColour)),
      com_tail_(solid_tail({kMarkDiameter, kMarkDiameter, kMarkDiameter}, kComColour)),
      sole_tail_(solid_tail({model.sole.length, model.sole.width, kSoleThickness}, kSoleColour)) {
  for (const Link& link : model.links) link_names_.push_back(nlohmann::json(link.name).dump());
  for (const Joint& joint : model.joints) {
    joint_names_.push_back(nlohmann::json(joint.name).dump());
    joint_keys_.push_back(quoted_key(joint.name));
    parent_[joint.child] = joint.parent;
  }
  for (std::size_t l = 0; l < model.links.size(); ++l)
    if (model.links[l].name == kPenLink) parent_[l] = model.pen_link;  // on its fixed joint
  trail_.reserve(static_cast<std::size_t>(kTrailChunk * DirectorRates::kDisplay.max) + 2);
}

std::string FoxgloveWriter::transforms(const Frame& f) const {
  std::string out;
  out.reserve(256 * f.links.size());
  JsonAppender json(out);
  const std::uint64_t time = foxglove_time(f.time);
  json.raw("{\"transforms\":[");
  for (std::size_t l = 0; l < f.links.size() && l < link_names_.size(); ++l) {
    const int parent = parent_[l];
    // The child's pose in the parent's frame: q = q_p* q_c, t = q_p* (p_c - p_p) q_p.
    const Eigen::Quaterniond child = orientation_of(f.links[l]);
    Eigen::Quaterniond q = child;
    Vec3 t = position_of(f.links[l]);
    if (parent >= 0) {
      const Eigen::Quaterniond to_parent = orientation_of(f.links[parent]).conjugate();
      q = to_parent * child;
      t = to_parent * (t - position_of(f.links[parent]));
    }
    if (l) json.raw(",");
    json.raw("{\"timestamp\":").time(time).raw(",\"parent_frame_id\":");
    json.raw(parent < 0 ? std::string("\"world\"") : link_names_[parent])
        .raw(",\"child_frame_id\":")
        .raw(link_names_[l]);
    json.raw(",\"translation\":").xyz({t.x(), t.y(), t.z()});
    json.raw(",\"rotation\":{\"x\":").number(q.x()).raw(",\"y\":").number(q.y());
    json.raw(",\"z\":").number(q.z()).raw(",\"w\":").number(q.w()).raw("}}");
  }
  json.raw("]}");
  return out;
}

std::string FoxgloveWriter::joint_states(const Frame& f) const {
  std::string out;
  out.reserve(160 * joint_names_.size());
  JsonAppender json(out);
  json.raw("{\"timestamp\":").time(foxglove_time(f.time)).raw(",\"joints\":[");
  for (std::size_t j = 0; j < joint_names_.size(); ++j) {
    if (j) json.raw(",");
    json.raw("{\"name\":").raw(joint_names_[j]).raw(",\"position\":").number(f.q[j]);
    json.raw(",\"velocity\":").number(f.qd[j]).raw(",\"acceleration\":").number(f.qdd[j]);
    json.raw(",\"effort\":").number(f.torque[j]).raw("}");
  }
  json.raw("]}");
  return out;
}

std::string FoxgloveWriter::power(const Frame& f) const {
  std::string out;
  out.reserve(48 * joint_keys_.size() + 64);
  JsonAppender json(out);
  json.raw("{\"timestamp\":").time(foxglove_time(f.time)).raw(",\"total\":").number(f.power);
  json.raw(",\"joints\":").by_name(joint_keys_, f.joint_power).raw("}");
  return out;
}

void FoxgloveWriter::extend_trail(const Frame& f) {
  const long chunk = static_cast<long>(std::floor(f.time / kTrailChunk));
  if (chunk != chunk_) {
    // A new entity, joined to the last one by its first point (none after a reset).
    const bool joined = !trail_.empty() && chunk == chunk_ + 1;
    const std::array<double, 3> last = joined ? trail_.back() : f.pen;
    trail_.clear();
    if (joined) trail_.push_back(last);
    chunk_ = chunk;
  }
  if (trail_.size() < trail_.capacity()) trail_.push_back(f.pen);
}

const std::string& FoxgloveWriter::ground_marks(const Frame& f) {
  const bool reset = marks_index_ >= 0 && f.index < marks_index_;
  marks_index_ = f.index;
  if (reset) {
    trail_.clear();
    chunk_ = -1;
    deleted_ = true;  // the next message deletes what the client holds
  }
  extend_trail(f);
  marks_.clear();
  JsonAppender json(marks_);
  const std::uint64_t time = foxglove_time(f.time);
  json.raw("{\"deletions\":[");
  if (deleted_) json.raw("{\"timestamp\":").time(time).raw(",\"type\":1,\"id\":\"\"}");
  deleted_ = false;
  json.raw("],\"entities\":[");
  append_entity_head(json, time, "marks", -1, 0.0);
  json.raw(",\"spheres\":[");
  append_solid(json, at(f.zmp), zmp_tail_);
  json.raw(",");
  append_solid(json, at({f.com[0], f.com[1], f.zmp[2]}), com_tail_);
  const Pose foot = pose_of(f.links[model_.foot[static_cast<int>(f.support)]]);
  Pose sole = foot;
  sole.translation() = foot * model_.sole.centre;
  json.raw("],\"cubes\":[");
  append_solid(json, sole, sole_tail_);
  json.raw("],\"arrows\":[");
  if (norm(f.push) > 0.0) append_push(json, f, pose_of(f.links[model_.trunk]));
  json.raw("],\"lines\":[]},");
  append_entity_head(json, time, "pen_trail/", chunk_, kTrailKept);
  json.raw(",\"spheres\":[],\"cubes\":[],\"arrows\":[],\"lines\":[{\"type\":0,\"pose\":");
  append_pose(json, Pose::Identity());
  json.raw(",\"thickness\":").number(kPenThickness).raw(",\"scale_invariant\":false,\"points\":[");
  for (std::size_t i = 0; i < trail_.size(); ++i) {
    if (i) json.raw(",");
    json.xyz(trail_[i]);
  }
  json.raw("],\"color\":");
  append_colour(json, kPenColour);
  json.raw("}]}]}");
  return marks_;
}

const std::vector<WalkEvent>& FoxgloveWriter::events(const Frame& f,
                                                     const std::function<std::string()>& tipping_reason) {
  events_.clear();
  const bool pushed = norm(f.push) > 0.0;
  if (last_index_ >= 0 && f.index < last_index_) {
    events_.push_back({WalkEvent::reset, "reset: back to the start of the gait"});
  } else if (last_index_ >= 0) {
    if (f.step != last_step_) {
      std::ostringstream text;
      text << "step " << f.step << " on the " << side_name(f.support) << " foot";
      events_.push_back({WalkEvent::step, text.str()});
    }
    if (pushed && !last_pushed_) {
      std::ostringstream text;
      text << "push of (" << f.push[0] << ", " << f.push[1] << ", " << f.push[2] << ") N on the trunk";
      events_.push_back({WalkEvent::push, text.str()});
    }
    if (f.tipping && !last_tipping_) events_.push_back({WalkEvent::tipping, "tipping: " + tipping_reason()});
    if (f.paused != last_paused_)
      events_.push_back(f.paused ? WalkEvent{WalkEvent::pause, "paused"} : WalkEvent{WalkEvent::resume, "resumed"});
  }
  // Who drives and which robot is simulated: also on a recording's first frame, when not the defaults.
  if (f.controller != last_controller_)
    events_.push_back({WalkEvent::control, f.controller ? "an external controller is in charge: " +
                                                              controller_settings_to_json(*f.controller).dump()
                                                        : "the built-in control is in charge"});
  if (f.noise != last_noise_)
    events_.push_back(
        {WalkEvent::noise, f.noise ? "sensor noise: the built-in feedback reads " + noise_to_json(*f.noise).dump()
                                   : "sensor noise cleared: the built-in feedback reads the true state"});
  if (f.mismatch != last_mismatch_)
    events_.push_back({WalkEvent::mismatch, f.mismatch ? "model error: the robot simulated differs from the model: " +
                                                             mismatch_to_json(*f.mismatch).dump()
                                                       : "model error cleared: the robot simulated is the model"});
  last_index_ = f.index;
  last_step_ = f.step;
  last_tipping_ = f.tipping;
  last_pushed_ = pushed;
  last_paused_ = f.paused;
  last_controller_ = f.controller;
  last_noise_ = f.noise;
  last_mismatch_ = f.mismatch;
  return events_;
}

std::string FoxgloveWriter::robot_description(const std::string& urdf) { return nlohmann::json{{"data", urdf}}.dump(); }

std::string FoxgloveWriter::gait(const Solution& gait, long step, double time) {
  nlohmann::json message = solved_gait_json(gait);
  message["timestamp"] = time_json(time);
  message["status"] = "walking";
  message["step"] = step;
  return message.dump();
}

WalkEvent FoxgloveWriter::gait_taken(const Solution& gait) {
  return {WalkEvent::gait, "gait taken: step period " + std::to_string(gait.gait.step_period) + " s, step length " +
                               std::to_string(gait.gait.step_length) + " m"};
}

std::string FoxgloveWriter::event(const WalkEvent& event, const Frame& f) {
  static const char* const kNames[] = {"step",  "push",   "tipping", "reset",    "gait",
                                       "pause", "resume", "control", "mismatch", "noise"};
  static const int kLevels[] = {2, 3, 4, 2, 2, 2, 2, 2, 3, 3};  // foxglove.LogLevel: info, warning, error
  static_assert(std::size(kNames) == WalkEvent::kKinds && std::size(kLevels) == WalkEvent::kKinds);
  return nlohmann::json{{"timestamp", time_json(f.time)},
                        {"level", kLevels[event.kind]},
                        {"message", event.message},
                        {"name", std::string("bopbop/") + kNames[event.kind]},
                        {"file", ""},
                        {"line", 0},
                        {"event", kNames[event.kind]},
                        {"step", f.step}}
      .dump();
}

}  // namespace bopbop::api
