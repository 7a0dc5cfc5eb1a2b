// Recordings of the live walk (docs/api.md, "Recordings"): GET /api/recorder, POST
// /api/recorder/start and /stop; POST /api/recordings (the last N seconds of the ring), GET
// /api/recordings, GET and DELETE /api/recordings/{name}.
#include "recording_files.hpp"
#include "request_fields.hpp"
#include "resources.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

using nlohmann::json;

namespace {

json info_json(const RecordingInfo& info) {
  return {
      {"name", info.name},
      {"bytes", {{"mcap", info.mcap_bytes}, {"csv", info.csv_bytes}}},
      {"href", {{"mcap", "/api/recordings/" + info.name}, {"csv", "/api/recordings/" + info.name + "?format=csv"}}}};
}

json recorder_json(const WalkRecorder& recorder) {
  const auto running = recorder.running();
  json state = {{"recording", running.has_value()},
                {"ring_seconds", WalkRecorder::kRingSeconds},
                {"ring_frames", recorder.capacity()},
                {"display_rate", recorder.display_rate()}};
  if (running) {
    state["name"] = running->name;
    state["frames"] = running->frames;
  }
  return state;
}

// The frames' files written and kept on a worker (JSON and fsyncs: tens of milliseconds), with the
// body walked (the ring holds no frame of another: a change of body clears it).
void keep(ApiContext& context, Call& call, const std::string& name, Recording recording) {
  auto frames = std::make_shared<Recording>(std::move(recording));
  context.workers.run(call.request, call.respond, [&context, name, frames, robot = context.live.robot()] {
    const RecordingFiles files =
        write_recording(*frames, robot->model, robot->urdf, context.live.recorder().display_rate());
    json body = info_json(context.recordings.put(name, files));
    body["frames"] = frames->size();
    body["start"] = frames->front().frame.time;
    body["end"] = frames->back().frame.time;
    ApiResponse response = http::json_response(201, body);
    response.headers.emplace_back("Location", "/api/recordings/" + name);
    return response;
  });
}

std::string name_of(const json& body) {
  if (!body.contains("name") || !body["name"].is_string())
    throw invalid("name", "name must be a string of 1 to 64 of A-Z a-z 0-9 _ -");
  return body["name"].get<std::string>();
}

}  // namespace

void get_recorder(ApiContext& context, Call& call) {
  call.respond(http::json_response(200, recorder_json(context.live.recorder())));
}

void post_recorder_start(ApiContext& context, Call& call) {
  const json body = http::json_body(call.request, true);
  only_fields(body, {"name"});
  const std::string name = name_of(body);
  context.recordings.check_new(name);
  context.live.recorder().start(name);
  call.respond(http::json_response(200, recorder_json(context.live.recorder())));
}

void post_recorder_stop(ApiContext& context, Call& call) {
  auto [name, recording] = context.live.recorder().stop();
  keep(context, call, name, std::move(recording));
}

void post_recording(ApiContext& context, Call& call) {
  const json body = http::json_body(call.request, true);
  only_fields(body, {"name", "last"});
  required_fields(body, {"name", "last"});
  const std::string name = name_of(body);
  const double last = number_in(body["last"], "last", {0.1, WalkRecorder::kRingSeconds}, "s");
  context.recordings.check_new(name);
  keep(context, call, name, context.live.recorder().last(last));
}

void list_recordings(ApiContext& context, Call& call) {
  json kept = json::array();
  for (const RecordingInfo& info : context.recordings.list()) kept.push_back(info_json(info));
  call.respond(http::json_response(200, {{"recordings", kept},
                                         {"max_recordings", context.recordings.max_recordings()},
                                         {"max_bytes", context.recordings.max_bytes()}}));
}

void get_recording(ApiContext& context, Call& call) {
  const std::string& name = call.params.at(0);
  RecordingStore::check_name(name);
  std::string format = "mcap";
  for (const auto& [key, value] : query_of(call.request.query, {"format"})) format = value;
  if (format != "mcap" && format != "csv") throw invalid("format", "format must be mcap or csv, got '" + format + "'");
  const bool csv = format == "csv";
  auto file = context.recordings.read(name, csv ? RecordingStore::Format::csv : RecordingStore::Format::mcap);
  if (!file) throw ApiError(404, "not_found", "no recording " + name);
  ApiResponse response;
  response.content_type = csv ? "text/csv" : "application/x-mcap";
  response.body = std::move(*file);
  response.headers.emplace_back("Content-Disposition", "attachment; filename=\"" + name + "." + format + "\"");
  call.respond(std::move(response));
}

void delete_recording(ApiContext& context, Call& call) {
  const std::string name = call.params.at(0);
  RecordingStore::check_name(name);
  context.workers.run(call.request, call.respond, [&context, name] {
    if (!context.recordings.remove(name)) throw ApiError(404, "not_found", "no recording " + name);
    ApiResponse response;
    response.status = 204;
    response.content_type.clear();
    return response;
  });
}

}  // namespace bopbop::api
