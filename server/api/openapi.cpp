#include "openapi.hpp"

#include "engine/solution_io.hpp"
#include "http/access_control.hpp"
#include "request_fields.hpp"
#include "resources.hpp"
#include "router.hpp"

#include <nlohmann/json.hpp>

#include <cctype>
#include <map>

namespace bopbop::api {

namespace {

using nlohmann::json;

json ref(const std::string& schema) { return {{"$ref", "#/components/schemas/" + schema}}; }
json number(const std::string& description) { return {{"type", "number"}, {"description", description}}; }
json ranged(const Range& r, const std::string& description) {
  return {{"type", "number"}, {"minimum", r.min}, {"maximum", r.max}, {"description", description}};
}
json object(json properties, json required = json::array()) {
  json o = {{"type", "object"}, {"properties", std::move(properties)}};
  if (!required.empty()) o["required"] = std::move(required);
  return o;
}
json strict(json properties, json required = json::array()) {
  json o = object(std::move(properties), std::move(required));
  o["additionalProperties"] = false;
  return o;
}
json array_of(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
json vec3(const std::string& description) {
  json v = array_of(json{{"type", "number"}});
  v["minItems"] = 3;
  v["maxItems"] = 3;
  v["description"] = description;
  return v;
}

json gait_schemas() {
  json segment =
      strict({{"until", number("phase of the step at which the segment ends, (0, 1], increasing; the last is 1")},
              {"x", number("ZMP forward of the sole centre, m (inside the sole)")},
              {"y", number("ZMP towards the inside, m (inside the sole)")}},
             {"until", "x"});
  json schedule = array_of(ref("ZmpSegment"));
  schedule["minItems"] = 1;
  schedule["maxItems"] = GaitParameters::kMaxSegments;
  json gait = strict({{"step_period", ranged(GaitParameters::kPeriod, "s")},
                      {"step_length", ranged(GaitParameters::kLength, "m")},
                      {"zmp_schedule", schedule}});
  gait["description"] =
      "Unknown fields are refused. Absent fields keep their value (the live gait's for PUT /api/gait and "
      "sweeps, the paper's reference gait otherwise).";
  json summary_properties = {{"converged", {{"type", "boolean"}}}};
  for (const char* field : kSummaryFields) summary_properties[field] = {{"type", "number"}};
  json solved = object(
      {{"gait", ref("GaitParameters")},
       {"summary", ref("Summary")},
       {"support_foot", {{"type", "string"}, {"enum", {"right", "left"}}}},
       {"status",
        {{"type", "string"},
         {"enum", {"pending", "walking"}},
         {"description", "PUT /api/gait: pending until the change arrives, or walking from a reset"}}},
       {"steps",
        {{"type", "integer"}, {"description", "steps until the new gait is walked (the gaits on the way, then it)"}}},
       {"applies", {{"type", "string"}}}});
  json live = object({{"gait", ref("GaitParameters")},
                      {"summary", ref("Summary")},
                      {"support_foot", {{"type", "string"}}},
                      {"pending",
                       {{"description", "the gait taken at the next step boundary, or null"},
                        {"nullable", true},
                        {"allOf", {ref("SolvedGait")}}}}});
  json per_joint = array_of(array_of(json{{"type", "number"}}));
  json samples = object({{"t", array_of(json{{"type", "number"}})},
                         {"q", per_joint},
                         {"qd", per_joint},
                         {"qdd", per_joint},
                         {"torque", per_joint},
                         {"power", per_joint},
                         {"zmp", per_joint},
                         {"com", per_joint},
                         {"pen", per_joint}});
  json solution = object({{"gait", ref("GaitParameters")},
                          {"summary", ref("Summary")},
                          {"support_foot", {{"type", "string"}}},
                          {"frame", {{"type", "string"}}},
                          {"joints", array_of(json{{"type", "string"}})},
                          {"samples", samples}});
  return {{"ZmpSegment", segment}, {"GaitParameters", gait}, {"Summary", object(summary_properties)},
          {"SolvedGait", solved},  {"LiveGait", live},       {"Solution", solution}};
}

const char* const kParameterNames =
    "a gait parameter: step_period (s), step_length (m), zmp_schedule[I].x or zmp_schedule[I].y (m, segment I)";

json sweep_schemas() {
  json axis = strict({{"parameter", {{"type", "string"}, {"description", kParameterNames}}},
                      {"from", number("first value, s or m, inside the parameter's range")},
                      {"to", number("last value (inclusive)")},
                      {"step", number("spacing, > 0")}},
                     {"parameter", "from", "to", "step"});
  json request =
      strict({{"parameter", {{"type", "string"}, {"description", "a one-axis sweep: " + std::string(kParameterNames)}}},
              {"from", number("first value, s or m, inside the parameter's range")},
              {"to", number("last value (inclusive)")},
              {"step", number("spacing, > 0; at most 200 points")},
              {"grid", array_of(ref("GridAxis"))},
              {"gait", ref("GaitParameters")}});
  request["description"] =
      "Either parameter, from, to and step (one axis) or grid (the product of its axes, the last varying fastest); "
      "at most 200 points in all.";
  json result = object({{"coordinates", {{"type", "object"}, {"description", "the point's value on each axis"}}},
                        {"gait", ref("GaitParameters")},
                        {"summary", ref("Summary")},
                        {"error", ref("ErrorDetail")}});
  json axis_values = object({{"parameter", {{"type", "string"}}}, {"values", array_of(json{{"type", "number"}})}});
  json sweep = object({{"id", {{"type", "string"}}},
                       {"state", {{"type", "string"}, {"enum", {"running", "done", "cancelled"}}}},
                       {"parameter", {{"type", "string"}, {"description", "the swept parameter of a one-axis sweep"}}},
                       {"parameters", array_of(json{{"type", "string"}})},
                       {"done", {{"type", "integer"}}},
                       {"total", {{"type", "integer"}}},
                       {"elapsed", number("s")},
                       {"axes", array_of(axis_values)},
                       {"results", array_of(result)}});
  return {{"GridAxis", axis},
          {"SweepRequest", request},
          {"SweepStarted", object({{"id", {{"type", "string"}}},
                                   {"state", {{"type", "string"}}},
                                   {"total", {{"type", "integer"}}},
                                   {"href", {{"type", "string"}}}})},
          {"Sweep", sweep},
          {"SweepList", object({{"sweeps", array_of(ref("Sweep"))}})}};
}

json optimization_schemas() {
  json bound = strict({{"parameter", {{"type", "string"}, {"description", kParameterNames}}},
                       {"min", number("s or m; default: the parameter's lowest accepted value")},
                       {"max", number("s or m; default: its highest")}},
                      {"parameter"});
  json vary_item = {{"oneOf", {{{"type", "string"}, {"description", kParameterNames}}, ref("SearchBound")}}};
  json criteria = json::array();
  for (const char* name : study::kCriterionNames) criteria.push_back(name);
  json request = strict(
      {{"vary", array_of(vary_item)},
       {"criterion", {{"type", "string"}, {"enum", criteria}, {"default", "energy_per_metre"}}},
       {"speed", ranged(study::kSpeed, "m/s: L / T held fixed (step_length is then not searched)")},
       {"gait", ref("GaitParameters")},
       {"max_evaluations",
        {{"type", "integer"}, {"minimum", 1}, {"maximum", ApiLimits{}.optimization_evaluations}, {"default", 1000}}},
       {"tolerance", ranged(study::OptimizeOptions::kTolerance, "final poll step, a fraction of each range")}},
      {"vary"});
  request["description"] = "gait is the start, partial over the live gait.";
  json point =
      object({{"gait", ref("GaitParameters")}, {"value", number("the criterion")}, {"summary", ref("Summary")}});
  json result = object({{"criterion", {{"type", "string"}}},
                        {"unit", {{"type", "string"}}},
                        {"speed", {{"type", "number"}, {"nullable", true}}},
                        {"vary", array_of(ref("SearchBound"))},
                        {"optimum", point},
                        {"start", point},
                        {"reference", point},
                        {"improvement", number("1 - optimum / reference")},
                        {"evaluations", {{"type", "integer"}}},
                        {"infeasible", {{"type", "integer"}}},
                        {"step", number("the final poll step, a fraction of each range")},
                        {"stop", {{"type", "string"}, {"enum", {"converged", "max_evaluations", "cancelled"}}}},
                        {"path", array_of(object({{"evaluations", {{"type", "integer"}}},
                                                  {"step", number("fraction of each range")},
                                                  {"value", number("the criterion")},
                                                  {"point", {{"type", "object"}}}}))}});
  json job = object({{"id", {{"type", "string"}}},
                     {"state", {{"type", "string"}, {"enum", {"running", "done", "cancelled", "failed"}}}},
                     {"criterion", {{"type", "string"}}},
                     {"evaluations", {{"type", "integer"}}},
                     {"max_evaluations", {{"type", "integer"}}},
                     {"best", {{"type", "number"}, {"nullable", true}}},
                     {"elapsed", number("s")},
                     {"result", result},
                     {"error", ref("ErrorDetail")}});
  return {{"SearchBound", bound},
          {"OptimizationRequest", request},
          {"OptimizationStarted",
           object({{"id", {{"type", "string"}}}, {"state", {{"type", "string"}}}, {"href", {{"type", "string"}}}})},
          {"Optimization", job},
          {"OptimizationList", object({{"optimizations", array_of(ref("Optimization"))}})}};
}

// figures.json of `bopbop figures` (docs/results.md, "The data for the web analysis view").
json figures_schema() {
  const json text = {{"type", "string"}}, numbers = array_of(json{{"type", "number"}});
  json series = object({{"label", text},
                        {"axis", {{"type", "string"}, {"enum", {"y", "y2"}}}},
                        {"dashed", {{"type", "boolean"}}},
                        {"points", {{"type", "boolean"}, {"description", "mark the grid points"}}},
                        {"x", numbers},
                        {"y", numbers}});
  json marker =
      object({{"axis", {{"type", "string"}, {"enum", {"x", "y2"}}}}, {"value", {{"type", "number"}}}, {"label", text}});
  json panel = object({{"title", text},
                       {"x_label", text},
                       {"y_label", text},
                       {"y2_label", text},
                       {"y2_range", numbers},
                       {"markers", array_of(marker)},
                       {"series", array_of(series)}});
  json figure = object({{"id", text},
                        {"number", {{"type", "integer"}, {"description", "the paper's figure, 4 to 7"}}},
                        {"title", text},
                        {"paper_caption", text},
                        {"columns", array_of(object({{"name", text}, {"unit", text}, {"meaning", text}}))},
                        {"panels", array_of(panel)}});
  json claim = object({{"figure", {{"type", "integer"}}},
                       {"verdict", {{"type", "string"}, {"enum", {"holds", "partly", "not reproduced"}}}},
                       {"paper", text},
                       {"bopbop", text}});
  json document =
      object({{"source", text},
              {"robot", text},
              {"reference_gait", ref("GaitParameters")},
              {"figures", array_of(figure)},
              {"claims", array_of(claim)},
              {"infeasible", array_of(object({{"gait", ref("GaitParameters")}, {"error", ref("ErrorDetail")}}))}});
  document["description"] = "Series values are in the units their labels name (degrees for trunk angles), else SI.";
  return document;
}

json other_schemas() {
  const json kept_name = {{"type", "string"}, {"pattern", "^[A-Za-z0-9_-]{1,64}$"}};  // presets', recordings'
  json detail =
      object({{"code", {{"type", "string"}}}, {"message", {{"type", "string"}}}, {"field", {{"type", "string"}}}},
             {"code", "message"});
  return {
      {"ErrorDetail", detail},
      {"Error", object({{"error", ref("ErrorDetail")}}, {"error"})},
      {"Health", object({{"status", {{"type", "string"}}},
                         {"version", {{"type", "string"}}},
                         {"session", {{"type", "string"}}},
                         {"uptime", number("s")}})},
      {"Model", object({{"description", {{"type", "string"}}},
                        {"mass", number("kg")},
                        {"links", array_of(json{{"type", "object"}})},
                        {"joints", array_of(json{{"type", "object"}})},
                        {"sole", {{"type", "object"}}},
                        {"pen", {{"type", "object"}}},
                        {"feet", {{"type", "object"}}},
                        {"revision", {{"type", "integer"}}}})},
      {"BodyParameters", object({{"height", number("m")},
                                 {"mass", number("kg")},
                                 {"hip_width", number("m")},
                                 {"foot_length", number("m")},
                                 {"foot_width", number("m")},
                                 {"trunk_mass_share", number("fraction")}})},
      {"BodyRequest",
       object(
           {{"parameters", ref("BodyParameters")}, {"urdf", {{"type", "string"}}}, {"gait", ref("GaitParameters")}})},
      {"Body", object({{"revision", {{"type", "integer"}}},
                       {"parameters", {{"nullable", true}, {"allOf", {ref("BodyParameters")}}}},
                       {"description", {{"type", "string"}}},
                       {"mass", number("kg")},
                       {"sole", {{"type", "object"}}},
                       {"urdf_bytes", {{"type", "integer"}}},
                       {"gait", ref("SolvedGait")}},
                      {"revision", "description", "mass", "sole"})},
      {"Sim", object({{"state", {{"type", "string"}, {"enum", {"running", "paused"}}}},
                      {"paused", {{"type", "boolean"}}},
                      {"speed", number("factor")},
                      {"time", number("s")},
                      {"step", {{"type", "integer"}}},
                      {"support_foot", {{"type", "string"}}},
                      {"walk", {{"type", "string"}, {"enum", {"walking", "falling", "fallen"}}}},
                      {"tipping", {{"type", "boolean"}}},
                      {"tipping_reason", {{"type", "string"}}},
                      {"fall", {{"nullable", true}, {"allOf", {ref("Fall")}}}},
                      {"auto_reset_in",
                       {{"type", "number"},
                        {"nullable", true},
                        {"description", "s until a fallen walk nobody watches resets itself"}}},
                      {"gait_pending", {{"type", "boolean"}}},
                      {"pending_steps", {{"type", "integer"}}},
                      {"controller", ref("ControllerStatus")},
                      {"mismatch", ref("ModelMismatch")},
                      {"noise", {{"nullable", true}, {"allOf", {ref("SensorNoise")}}}}})},
      {"SensorNoise",
       strict({{"encoder_angle", ranged({0.0, 0.1}, "rad, the encoders' angle noise (standard deviation)")},
               {"encoder_rate", ranged({0.0, 10.0}, "rad/s, their rate noise")},
               {"encoder_resolution", ranged({0.0, 0.1}, "rad, an encoder step (0: none)")},
               {"cop", ranged({0.0, 0.05}, "m, the centre of pressure's noise")},
               {"normal_force", ranged({0.0, 200.0}, "N")},
               {"imu_angle", ranged({0.0, 0.1}, "rad")},
               {"imu_rate", ranged({0.0, 10.0}, "rad/s")},
               {"imu_rate_bias", vec3("rad/s, each within 1")},
               {"seed", {{"type", "integer"}, {"minimum", 0}}}})},
      {"ControllerStatus",
       object({{"in_charge", {{"type", "string"}, {"enum", {"built-in", "external"}}}},
               {"released", {{"type", "string"}, {"description", "why the last external controller was let go"}}},
               {"rate", number("Hz, control instants per simulated second (external only)")},
               {"timing", {{"type", "string"}, {"enum", {"lock-step", "real-time"}}}},
               {"on_miss", {{"type", "string"}, {"enum", {"hold", "built-in"}}}},
               {"feedback", {{"type", "boolean"}, {"description", "the built-in feedback stays on"}}},
               {"answers", {{"type", "integer"}, {"description", "of the controller in charge, else of the last one"}}},
               {"misses", {{"type", "integer"}, {"description", "real-time deadlines missed, likewise"}}}})},
      {"Fall",
       object({{"cause",
                {{"type", "string"},
                 {"enum", {"zmp_left_sole", "foot_lifted", "trunk_over", "bad_landing", "stumbled", "non_finite"}}}},
               {"foot", {{"type", "string"}, {"enum", {"right", "left"}}}},
               {"edge", {{"type", "string"}, {"enum", {"toe", "heel", "outer edge", "inner edge"}}}},
               {"direction", {{"type", "string"}}},
               {"beyond", number("m past the edge (zmp_left_sole)")},
               {"time", number("s")},
               {"message", {{"type", "string"}}}})},
      {"SimChange", strict({{"paused", {{"type", "boolean"}}},
                            {"speed", ranged({0.1, 4.0}, "speed factor")},
                            {"mismatch", ref("ModelMismatch")},
                            {"noise", {{"nullable", true}, {"allOf", {ref("SensorNoise")}}}}})},
      {"LinkMismatch",
       strict({{"link", {{"type", "string"}, {"description", "a link with mass (GET /api/model)"}}},
               {"mass_scale", ranged({0.5, 2.0}, "the link's mass times this")},
               {"inertia_scale", ranged({0.5, 2.0}, "its rotational inertia times this (default: mass_scale)")},
               {"com_shift", vec3("m, the mass centre moved, link frame; each within 0.1")}},
              {"link"})},
      {"ModelMismatch",
       {{"type", "array"},
        {"items", ref("LinkMismatch")},
        {"description", "how the robot simulated differs from the model the gait is solved on ([]: it does not)"}}},
      {"Push", strict({{"force", vec3("N, world frame, on the trunk's mass centre")}, {"duration", number("s")}},
                      {"force", "duration"})},
      {"Applied",
       object({{"applied", {{"description", "the change, as asked (\"reset\" for a reset)"}}}, {"sim", ref("Sim")}})},
      {"Cancelled", object({{"id", {{"type", "string"}}}, {"cancel", {{"type", "boolean"}}}})},
      {"Stats", object({{"director", {{"type", "object"}}}, {"server", {{"type", "object"}}}})},
      {"Preset", object({{"name", kept_name}, {"gait", ref("GaitParameters")}})},
      {"PresetList", object({{"presets", array_of(ref("Preset"))}})},
      {"RecorderStart", strict({{"name", kept_name}}, {"name"})},
      {"RecordingLast",
       strict({{"name", kept_name}, {"last", ranged({0.1, WalkRecorder::kRingSeconds}, "s of display frames")}},
              {"name", "last"})},
      {"Recorder", object({{"recording", {{"type", "boolean"}}},
                           {"name", {{"type", "string"}}},
                           {"frames", {{"type", "integer"}, {"description", "frames recorded since the start"}}},
                           {"ring_seconds", number("s of display frames the ring holds")},
                           {"ring_frames", {{"type", "integer"}}},
                           {"display_rate", number("Hz")}})},
      {"Recording", object({{"name", kept_name},
                            {"bytes", object({{"mcap", {{"type", "integer"}}}, {"csv", {{"type", "integer"}}}})},
                            {"href", object({{"mcap", {{"type", "string"}}}, {"csv", {{"type", "string"}}}})},
                            {"frames", {{"type", "integer"}, {"description", "when just kept"}}},
                            {"start", number("s, simulated time of the first frame, when just kept")},
                            {"end", number("s, simulated time of the last frame, when just kept")}})},
      {"RecordingList", object({{"recordings", array_of(ref("Recording"))},
                                {"max_recordings", {{"type", "integer"}}},
                                {"max_bytes", {{"type", "integer"}}}})},
      {"Figures", figures_schema()},
      {"OpenApi", {{"type", "object"}}}};
}

const std::map<int, const char*> kErrorMeaning = {
    {400, "malformed or out of range: the field and the accepted range are named"},
    {404, "unknown path or name"},
    {405, "wrong method"},
    {413, "body larger than 64 KiB"},
    {415, "body not sent as application/json"},
    {409,
     "in conflict with the state as it is (the reason is given): a gait change that would fall, a recording name "
     "already kept, a recording already running or none running; nothing changed"},
    {422, "well-formed but infeasible: no periodic gait (the reason is given); nothing changed"},
    {401, "the server has an access token and the request did not carry it (Authorization: Bearer)"},
    {429,
     "over a limit (solves waiting, sweeps or searches running, presets or recordings kept, bytes of recordings); "
     "Retry-After when it is temporary"},
};

json path_parameters(const std::string& path) {
  json parameters = json::array();
  for (std::size_t open = path.find('{'); open != std::string::npos; open = path.find('{', open + 1)) {
    const std::string name = path.substr(open + 1, path.find('}', open) - open - 1);
    parameters.push_back({{"name", name}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}});
  }
  return parameters;
}

json operation(const Route& route) {
  json op = {{"summary", route.summary}};
  const json parameters = path_parameters(route.path);
  if (!parameters.empty()) op["parameters"] = parameters;
  if (!route.request_schema.empty())
    op["requestBody"] = {{"required", route.body_required},
                         {"content", {{"application/json", {{"schema", ref(route.request_schema)}}}}}};
  json success = {{"description", "success"}};
  if (!route.response_schema.empty())
    success["content"] = {{"application/json", {{"schema", ref(route.response_schema)}}}};
  json responses = {{std::to_string(route.success), success}};
  std::vector<int> errors = route.errors;
  if (http::changes_state(route.method)) errors.push_back(401);  // every change, when the server has a token
  for (int status : errors)
    responses[std::to_string(status)] = {{"description", kErrorMeaning.at(status)},
                                         {"content", {{"application/json", {{"schema", ref("Error")}}}}}};
  op["responses"] = responses;
  return op;
}

}  // namespace

json openapi_document(const std::vector<Route>& routes) {
  json paths = json::object();
  for (const Route& route : routes) paths[route.path][lowercase(route.method)] = operation(route);
  paths["/ws"]["get"] = {{"summary",
                          "The WebSocket stream (server to client): hello, then one state frame per display tick; "
                          "gait, sweep and error messages"},
                         {"responses",
                          {{"101", {{"description", "Switching Protocols: see docs/api.md for the messages"}}},
                           {"426", {{"description", "not a WebSocket upgrade"}}}}}};
  json schemas = gait_schemas();
  schemas.update(sweep_schemas());
  schemas.update(optimization_schemas());
  schemas.update(other_schemas());
  return {{"openapi", "3.0.3"},
          {"info",
           {{"title", "BopBop"},
            {"version", BOPBOP_VERSION},
            {"description",
             "Biped walking simulator: the REST API of bopbop serve. Errors are {\"error\": {code, message, field}}; "
             "503 when the server holds its maximum of connections."}}},
          {"paths", paths},
          {"components", {{"schemas", schemas}}}};
}

void get_openapi(ApiContext& context, Call& call) { call.respond(raw_json(context.openapi_body)); }

}  // namespace bopbop::api
