// GET /api/presets, GET, PUT and DELETE /api/presets/{name}: saved gait parameters.
#include "resources.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

using nlohmann::json;

namespace {

// {"presets": [{"name", "gait"}, ...]} sorted by name: GET /api/presets' body.
json preset_list(const PresetStore& store) {
  json presets = json::array();
  for (const auto& [name, gait] : store.list()) presets.push_back({{"name", name}, {"gait", gait_to_json(gait)}});
  return presets;
}

// Tells every WebSocket client of the change (after it is on disk), so that pages follow each
// other's saves: {"type": "presets", "change": "saved", "name", "gait"} or {..., "deleted",
// "name"}. The preset, not the list: a save costs the same with one preset kept or a thousand.
void announce(ApiContext& context, const char* change, const std::string& name, const GaitParameters* gait) {
  json event{{"type", "presets"}, {"change", change}, {"name", name}};
  if (gait) event["gait"] = gait_to_json(*gait);
  context.broadcast.send_event(event.dump());
}

}  // namespace

void list_presets(ApiContext& context, Call& call) {
  call.respond(http::json_response(200, {{"presets", preset_list(context.presets)}}));
}

void get_preset(ApiContext& context, Call& call) {
  const std::string& name = call.params.at(0);
  const auto gait = context.presets.get(name);
  if (!gait) throw ApiError(404, "not_found", "no preset " + name);
  call.respond(http::json_response(200, {{"name", name}, {"gait", gait_to_json(*gait)}}));
}

// A partial body keeps the paper's reference values: a preset is complete on disk. Writes and
// deletes (fsyncs: milliseconds to tens of them) run on a worker.
void put_preset(ApiContext& context, Call& call) {
  const std::string name = call.params.at(0);
  PresetStore::check_name(name);
  const GaitParameters gait = gait_from_json(http::json_body(call.request, true));
  validate(gait, context.robot.model.sole);
  context.workers.run(call.request, call.respond, [&context, name, gait] {
    const bool created = context.presets.put(name, gait);
    announce(context, "saved", name, &gait);
    ApiResponse response = http::json_response(created ? 201 : 200, {{"name", name}, {"gait", gait_to_json(gait)}});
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
