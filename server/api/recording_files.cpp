#include "recording_files.hpp"

#include "engine/solution_io.hpp"
#include "http/message.hpp"
#include "json_appender.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace bopbop::api {

namespace {

constexpr const char* kProfile = "";  // no well-known profile: JSON messages described by JSON Schemas
const std::string kLibrary = std::string("bopbop ") + BOPBOP_VERSION;
constexpr int kCsvDigits = 10;  // significant digits of the CSV's numbers

// ",v" as an ostream at precision 10 writes it (%.10g), at half the cost (write_significant).
void put_number(std::ostream& out, double v) {
  if (!std::isfinite(v)) {
    out << ',' << v;
    return;
  }
  char buffer[32] = {','};
  out.write(buffer, write_significant(buffer + 1, buffer + sizeof buffer, v, kCsvDigits) - buffer);
}

}  // namespace

McapRecordingWriter::McapRecordingWriter(const Model& model, const std::string& urdf, double display_rate,
                                         std::ostream& out)
    : urdf_(urdf), display_rate_(display_rate), messages_(model), states_(model), mcap_(out, kProfile, kLibrary) {
  // One schema per channel, with the channel's id: their names are all different.
  std::vector<ChannelInfo> channels = foxglove_channels(model);
  channels.push_back(state_channel(model));
  for (const ChannelInfo& channel : channels) {
    const auto id = static_cast<std::uint16_t>(channel.id);
    mcap_.add_schema({id, channel.schema_name, "jsonschema", channel.schema.dump()});
    mcap_.add_channel({id, id, channel.topic, "json", {}});
  }
}

void McapRecordingWriter::message(FoxgloveChannel channel, const std::string& payload) {
  mcap_.add_message(static_cast<std::uint16_t>(channel), sequence_[channel]++, clock_, clock_, payload);
}

void McapRecordingWriter::add(const RecordedFrame& recorded) {
  const Frame& f = recorded.frame;
  if (frames_ == 0)
    clock_ = foxglove_time(f.time);
  else
    clock_ += f.time >= last_time_ ? foxglove_time(f.time - last_time_) : foxglove_time(1.0 / display_rate_);
  last_time_ = f.time;
  const std::string& marks = messages_.ground_marks(f);  // every frame: the trail is made of them
  if (frames_++ == 0) message(kRobotDescription, FoxgloveWriter::robot_description(urdf_));
  message(kTransforms, messages_.transforms(f));
  message(kJointStates, messages_.joint_states(f));
  message(kPower, messages_.power(f));
  message(kGroundMarks, marks);
  message(kState, states_.state(f));
  for (const WalkEvent& event : messages_.events(f, [&recorded] { return recorded.tipping_reason; }))
    message(kEvents, FoxgloveWriter::event(event, f));
  if (recorded.gait && recorded.gait != gait_) {
    if (gait_) message(kEvents, FoxgloveWriter::event(FoxgloveWriter::gait_taken(*recorded.gait), f));
    gait_ = recorded.gait;
    message(kGait, FoxgloveWriter::gait(*gait_, f.step, f.time));
  }
}

void McapRecordingWriter::finish() {
  std::ostringstream rate;
  rate << display_rate_;
  mcap_.add_metadata("bopbop.recording", {{"display_rate_hz", rate.str()},
                                          {"frames", std::to_string(frames_)},
                                          {"world_frame", "x forward, y left, z up; m, rad, N m, W"}});
  mcap_.finish();
}

CsvRecordingWriter::CsvRecordingWriter(const Model& model, double display_rate, std::ostream& out) : out_(out) {
  out_ << std::setprecision(kCsvDigits);
  out_ << "# bopbop recording: one row per frame at " << display_rate << " Hz; t is the simulated time (s)\n"
       << "# world frame: x forward, y left, z up; m, rad, rad/s, rad/s^2, N m, W; link orientations are unit"
          " quaternions qw qx qy qz\n";
  write_samples_csv_columns(model, out_);
  write_link_pose_columns(model, out_);
  out_ << "\n";
}

void CsvRecordingWriter::add(const RecordedFrame& recorded) {
  const Frame& f = recorded.frame;
  out_ << f.time;
  for (const auto* values : {&f.q, &f.qd, &f.qdd, &f.torque, &f.joint_power})
    for (double v : *values) put_number(out_, v);
  put_number(out_, f.zmp[0]);
  put_number(out_, f.zmp[1]);
  for (double v : f.com) put_number(out_, v);
  for (double v : f.pen) put_number(out_, v);
  write_link_poses(f, out_);
  out_ << "\n";
}

void write_link_pose_columns(const Model& model, std::ostream& out) {
  for (const Link& l : model.links)
    for (const char* c : {"x", "y", "z", "qw", "qx", "qy", "qz"}) out << "," << l.name << ":" << c;
}

void write_link_poses(const Frame& frame, std::ostream& out) {
  for (const LinkPose& p : frame.links) {
    for (double v : p.position) put_number(out, v);
    for (double v : p.orientation) put_number(out, v);
  }
}

RecordingFiles write_recording(const Recording& recording, const Model& model, const std::string& urdf,
                               double display_rate) {
  if (recording.empty()) throw http::ApiError(400, "invalid_parameter", "the recording has no frame", "frames");
  std::ostringstream mcap, csv;
  McapRecordingWriter mcap_writer(model, urdf, display_rate, mcap);
  CsvRecordingWriter csv_writer(model, display_rate, csv);
  for (const RecordedFrame& frame : recording) {
    mcap_writer.add(frame);
    csv_writer.add(frame);
  }
  mcap_writer.finish();
  return {mcap.str(), csv.str()};
}

}  // namespace bopbop::api
