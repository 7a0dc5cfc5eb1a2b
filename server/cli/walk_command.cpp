// `bopbop walk`: the live walk without a browser. The gait is solved, then the Director is ticked
// (Director::tick, no wall clock: the output is as fast as the machine and the same on every run)
// and every frame is written: CSV, one row per frame, or JSON Lines, the WebSocket's own messages
// (a hello, then one state frame per line). --record FILE.mcap also writes the walk as the server
// records it (api/recording_files.hpp), frame by frame.
#include "subcommands.hpp"

#include "api/frame_json.hpp"
#include "api/recording_files.hpp"
#include "engine/director.hpp"
#include "engine/model_mismatch.hpp"
#include "engine/sensors.hpp"
#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <utility>

namespace bopbop::cli {

namespace {

struct WalkOptions {
  int steps = 4;
  std::string format;
  std::string record;  // FILE.mcap, or empty
  GaitParameters gait;
  DirectorRates rates;
  ModelMismatch mismatch;            // how the simulated robot differs from the model (--mismatch)
  std::optional<SensorNoise> noise;  // the built-in feedback's sensors' noise (--noise)
};

// A flag's JSON, given inline (it starts with `opener`) or as a file, made into a T by `from`,
// which may check it: what it throws is the flag's usage error.
template <class T, class From>
T json_flag(const Arguments& args, const std::string& name, char opener, From from) {
  std::string text = args.text(name);
  if (text.rfind(opener, 0) != 0) {
    std::ifstream in(text);
    if (!in) throw UsageError("--" + name + ": cannot read " + text);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  try {
    return from(nlohmann::json::parse(text));
  } catch (const nlohmann::json::exception& e) {
    throw UsageError("--" + name + ": not JSON: " + std::string(e.what()));
  } catch (const ParameterError& e) {
    throw UsageError("--" + name + ": " + std::string(e.what()));
  }
}

ModelMismatch mismatch_flag(const Arguments& args) {
  if (!args.has("mismatch")) return {};
  return json_flag<ModelMismatch>(args, "mismatch", '[', [](const nlohmann::json& j) { return mismatch_from_json(j); });
}

std::optional<SensorNoise> noise_flag(const Arguments& args) {
  if (!args.has("noise")) return std::nullopt;
  return json_flag<SensorNoise>(args, "noise", '{', [](const nlohmann::json& j) {
    SensorNoise noise = noise_from_json(j);
    validate(noise);
    return noise;
  });
}

WalkOptions walk_options(const Arguments& args) {
  WalkOptions o;
  o.steps = args.integer("steps", 1, 100000);
  o.format = args.text("format");
  if (args.has("record")) {
    o.record = args.text("record");
    const std::string ext = ".mcap";
    if (o.record.size() <= ext.size() || o.record.compare(o.record.size() - ext.size(), ext.size(), ext) != 0)
      throw UsageError("--record must name a FILE.mcap, got '" + o.record + "'");
  }
  if (o.format != "csv" && o.format != "json") throw UsageError("--format must be csv or json, got '" + o.format + "'");
  o.gait = gait_from_flags(args);
  o.rates.display = args.number("rate-display", DirectorRates::kDisplay, "Hz");
  o.rates.motion = args.number("rate-motion", DirectorRates::kMotion, "Hz");
  o.rates.world = args.number("rate-world", DirectorRates::kWorld, "Hz");
  o.mismatch = mismatch_flag(args);
  o.noise = noise_flag(args);
  return o;
}

// CSV: '#' lines saying what the columns are, a header, then one row per frame.
class CsvFrames {
 public:
  CsvFrames(const Model& model, const WalkOptions& o, std::ostream& out) : out_(out) {
    out_ << std::setprecision(10);
    out_ << "# bopbop walk: step_period " << o.gait.step_period << " s, step_length " << o.gait.step_length << " m, "
         << o.steps << " steps; rates: display " << o.rates.display << " Hz, motion " << o.rates.motion << " Hz, world "
         << o.rates.world << " Hz\n"
         << "# body: " << model.description << "\n";
    if (!o.mismatch.empty())
      out_ << "# mismatch (the robot simulated, against the model): " << mismatch_to_json(o.mismatch).dump() << "\n";
    if (o.noise) out_ << "# noise (the built-in feedback's sensors): " << noise_to_json(*o.noise).dump() << "\n";
    out_ << "# world frame: x forward, y left, z up; m, rad, W; link orientations are unit quaternions w x y z;"
            " time is the simulated state's\n";
    out_ << "index,time,step,support,tipping,power,zmp_x,zmp_y,zmp_z,com_x,com_y,com_z,pen_x,pen_y,pen_z";
    for (const Joint& j : model.joints) out_ << ",q:" << j.name;
    for (const Joint& j : model.joints) out_ << ",power:" << j.name;
    api::write_link_pose_columns(model, out_);
    out_ << "\n";
  }
  void write(const Frame& f) {
    out_ << f.index << "," << f.time << "," << f.step << "," << side_name(f.support) << ","
         << (f.tipping ? "true" : "false") << "," << f.power;
    for (const auto* v : {&f.zmp, &f.com, &f.pen})
      for (double x : *v) out_ << "," << x;
    for (double x : f.q) out_ << "," << x;
    for (double x : f.joint_power) out_ << "," << x;
    api::write_link_poses(f, out_);
    out_ << "\n";
  }

 private:
  std::ostream& out_;
};

// JSON Lines: the messages a WebSocket client receives.
class JsonFrames {
 public:
  JsonFrames(const Model& model, const DirectorRates& rates, std::ostream& out) : writer_(model), out_(out) {
    out_ << api::hello_message(model, rates, "bopbop-walk") << "\n";
  }
  void write(const Frame& f) { out_ << writer_.state(f) << "\n"; }

 private:
  api::FrameWriter writer_;
  std::ostream& out_;
};

// --record: the MCAP file of the server's recordings, written as the frames come.
class McapFrames {
 public:
  McapFrames(const Robot& robot, const WalkOptions& o) : file_(o.record, std::ios::binary) {
    if (!file_) throw UsageError("--record: cannot write " + o.record);
    writer_ = std::make_unique<api::McapRecordingWriter>(robot.model, robot.urdf, o.rates.display, file_);
  }
  void write(const Frame& f, const Director& director) {
    if (!frame_.gait || f.step != frame_.frame.step || f.tipping) {
      const SimStatus status = director.status();  // at a step boundary, or the walk stopped
      frame_.gait = status.gait;
      frame_.tipping_reason = status.tipping_reason;
    }
    frame_.frame = f;
    writer_->add(frame_);
  }
  void finish() { writer_->finish(); }

 private:
  std::ofstream file_;
  std::unique_ptr<api::McapRecordingWriter> writer_;
  api::RecordedFrame frame_;
};

// Ticks until the walk has made `steps` steps (frames of steps 0 to steps - 1 are written) or tips.
template <class Writer>
bool walk(Director& director, int steps, Writer& writer, McapFrames* record) {
  for (;;) {
    const Frame& f = director.tick();
    if (f.step >= steps) return true;
    writer.write(f);
    if (record) record->write(f, director);
    if (f.tipping) return false;
  }
}

int run_walk(const Arguments& args) {
  const WalkOptions o = walk_options(args);
  const Robot robot = load_robot_flag(args);
  SolveOptions solve;
  solve.rate = std::min(o.rates.motion, SolveOptions::kRate.max);  // samples at the motion rate where it can
  std::shared_ptr<const Solution> gait;
  try {
    gait = std::make_shared<const Solution>(solve_gait(robot.model, robot.human, o.gait, solve));
  } catch (const ParameterError& e) {
    throw UsageError(e.what());
  } catch (const InfeasibleGait& e) {
    std::cerr << "bopbop walk: infeasible gait: " << e.what() << "\n";
    return kExitInfeasible;
  }
  Output output(args);
  std::ostream& out = output.stream();
  Model simulated;
  try {
    simulated = mismatched(robot.model, o.mismatch);
  } catch (const ParameterError& e) {
    throw UsageError("--mismatch: " + std::string(e.what()));
  }
  Director director(robot, gait, o.rates, Control::balance, o.mismatch.empty() ? nullptr : &simulated);
  if (o.noise) director.post(set_noise_command(&*o.noise));  // taken at the first tick
  std::unique_ptr<McapFrames> record;
  if (!o.record.empty()) record = std::make_unique<McapFrames>(robot, o);
  bool walked;
  if (o.format == "csv") {
    CsvFrames writer(robot.model, o, out);
    walked = walk(director, o.steps, writer, record.get());
  } else {
    JsonFrames writer(robot.model, o.rates, out);
    walked = walk(director, o.steps, writer, record.get());
  }
  out.flush();
  if (record) record->finish();
  if (walked) return kExitOk;
  std::cerr << "bopbop walk: the robot tipped: " << director.status().tipping_reason << "\n";
  return kExitTipped;
}

}  // namespace

SubcommandEntry walk_subcommand() {
  return {
      {"walk",
       "Walk the gait live (the online dynamics under the Director) and write every frame; exit 4 if it tips.",
       {{"steps", "N", "steps to walk (1 to 100000)", "4"},
        {"format", "csv|json", "csv: one row per frame; json: JSON Lines, the WebSocket's hello then state frames",
         "csv"},
        {"period", "S", kPeriodHelp, "0.75"},
        {"length", "M", kLengthHelp, "0.204"},
        kZmpFlag,
        {"rate-display", "HZ", ranged("frames per simulated second", DirectorRates::kDisplay), "60"},
        {"rate-motion", "HZ", ranged("forward-dynamics steps per simulated second", DirectorRates::kMotion), "1000"},
        {"rate-world", "HZ", ranged("BopBop World's cycles per simulated second", DirectorRates::kWorld), "100"},
        kOutFlag,
        {"record", "FILE.mcap", "also write the walk there as MCAP, as the server records it (docs/api.md, Recordings)",
         ""},
        {"mismatch", "JSON|FILE.json",
         "model uncertainty: the simulated robot's links differ from the model's, [{link, mass_scale, "
         "inertia_scale, com_shift: [x, y, z] m}], inline or in a file",
         "none"},
        {"noise", "JSON|FILE.json",
         "sensor noise: the built-in feedback reads its encoders and the sole's pressure with it, {encoder_angle "
         "(rad), "
         "encoder_rate (rad/s), encoder_resolution (rad), cop (m), seed}, inline or in a file",
         "none"},
        kModelsFlag,
        kBodyFlag,
        kUrdfFlag}},
      run_walk};
}

}  // namespace bopbop::cli
