// GET /api/presets, GET, PUT and DELETE /api/presets/{name}: saved gait parameters.
#include "resources.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

using nlohmann::json;

namespace {

// Whether `preset` was saved on the body walked now (one saved before bodies could change was
// saved on the reference body).
bool same_body(const ApiContext& context, const Preset& preset) {
  const json& now = context.body.get()->request;
  if (!preset.body.is_null()) return preset.body == now;
  return now == json{{"parameters", body_to_json(BodyParameters{})}};
}

// {"name", "gait", "same_body"}, and with `body` its body (PUT /api/body's request, null if none).
json preset_json(const ApiContext& context, const std::string& name, const Preset& preset, bool body) {
  json j = {{"name", name}, {"gait", gait_to_json(preset.gait)}, {"same_body", same_body(context, preset)}};
  if (body) j["body"] = preset.body;
  return j;
}

// Tells every WebSocket client of the change (after it is on disk), so that pages follow each
// other's saves: {"type": "presets", "change": "saved", "name", "gait"} or {..., "deleted",
// "name"}. The preset, not the list: a save costs the same with one preset kept or a thousand.
void announce(ApiContext& context, const char* change, const std::string& name, const GaitParameters* gait) {
  json event{{"type", "presets"}, {"change", change}, {"name", name}};
  if (gait) event["gait"] = gait_to_json(*gait);
  context.broadcast.send_event(event.dump());
}

// The body a preset is saved with: the one asked for (made, so that a body that cannot be made is
// refused now, not when the preset is loaded), else the body walked now.
json body_to_keep(const ApiContext& context, const json& asked) {
  if (asked.is_null()) return context.body.get()->request;
  try {
    return served_body(asked, context.models).request;
  } catch (const ModelError& e) {
    throw ApiError(422, "invalid_body", e.what(), "body.urdf");
  }
}

}  // namespace

void list_presets(ApiContext& context, Call& call) {
  json presets = json::array();
  for (const auto& [name, preset] : context.presets.list())
    presets.push_back(preset_json(context, name, preset, false));
  call.respond(http::json_response(200, {{"presets", presets}}));
}

void get_preset(ApiContext& context, Call& call) {
  const std::string& name = call.params.at(0);
  const auto preset = context.presets.get(name);
  if (!preset) throw ApiError(404, "not_found", "no preset " + name);
  call.respond(http::json_response(200, preset_json(context, name, *preset, true)));
}

// A partial body keeps the paper's reference values: a preset is complete on disk. The body is
// kept with the gait. Writes and deletes (fsyncs: milliseconds to tens of them) run on a worker.
void put_preset(ApiContext& context, Call& call) {
  const std::string name = call.params.at(0);
  PresetStore::check_name(name);
  json request = http::json_body(call.request, true);
  const json asked = request.is_object() && request.contains("body") ? request["body"] : json();
  if (request.is_object()) request.erase("body");
  const GaitParameters gait = gait_from_json(request);
  validate(gait, context.robot()->model.sole);
  context.workers.run(call.request, call.respond, [&context, name, gait, asked] {
    const Preset preset{gait, body_to_keep(context, asked)};
    const bool created = context.presets.put(name, preset);
    announce(context, "saved", name, &gait);
    ApiResponse response = http::json_response(created ? 201 : 200, preset_json(context, name, preset, false));
    if (created) response.headers.emplace_back("Location", "/api/presets/" + name);
    return response;
  });
}

void delete_preset(ApiContext& context, Call& call) {
  const std::string name = call.params.at(0);
  PresetStore::check_name(name);
  context.workers.run(call.request, call.respond, [&context, name] {
    if (!context.presets.remove(name)) throw ApiError(404, "not_found", "no preset " + name);
    announce(context, "deleted", name, nullptr);
    ApiResponse response;
    response.status = 204;
    response.content_type.clear();
    return response;
  });
}

}  // namespace bopbop::api
