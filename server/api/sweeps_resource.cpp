// POST and GET /api/sweeps, GET and DELETE /api/sweeps/{id}: sweep jobs.
#include "request_fields.hpp"
#include "resources.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

using nlohmann::json;

void post_sweep(ApiContext& context, Call& call) {
  const json body = http::json_body(call.request, true);
  only_fields(body, {"parameter", "from", "to", "step", "gait"});
  required_fields(body, {"parameter", "from", "to", "step"});
  const std::string parameter = body.at("parameter").is_string() ? body.at("parameter").get<std::string>() : "";
  if (parameter != "step_period" && parameter != "step_length")
    throw invalid("parameter", "parameter must be \"step_period\" or \"step_length\"");
  const Range range = parameter == "step_period" ? GaitParameters::kPeriod : GaitParameters::kLength;
  const char* unit = parameter == "step_period" ? "s" : "m";
  const double from = number_in(body.at("from"), "from", range, unit), to = number_in(body.at("to"), "to", range, unit);
  const double step = number_in(body.at("step"), "step", {1e-6, range.max - range.min}, unit);
  const std::vector<double> values = study::range_values("step", from, to, step, context.limits.sweep_points);
  const json gait = body.value("gait", json::object());
  if (!gait.is_object())
    throw invalid("gait", "gait must be an object of gait parameters (a partial one keeps the live gait's)");
  const SimStatus status = context.live.status();
  const GaitParameters base = gait_from_json(gait, (status.next ? status.next : status.gait)->gait);
  validate(base, context.robot.model.sole);
  const std::string id = context.sweeps.start(parameter, study::sweep_grid(base, parameter, values));
  ApiResponse response = http::json_response(
      202, {{"id", id}, {"state", "running"}, {"total", values.size()}, {"href", "/api/sweeps/" + id}});
  response.headers.emplace_back("Location", "/api/sweeps/" + id);
  call.respond(std::move(response));
}

void list_sweeps(ApiContext& context, Call& call) { call.respond(http::json_response(200, context.sweeps.list())); }

void get_sweep(ApiContext& context, Call& call) {
  const std::string& id = call.params.at(0);
  if (accepts_csv(call.request)) {
    if (auto text = context.sweeps.results_csv(id)) {
      ApiResponse response;
      response.content_type = "text/csv; charset=utf-8";
      response.body = std::move(*text);
      return call.respond(std::move(response));
    }
  }
  const auto body = context.sweeps.describe(id);
  if (!body) throw ApiError(404, "not_found", "no sweep " + id);
  call.respond(http::json_response(200, *body));
}

void delete_sweep(ApiContext& context, Call& call) {
  const std::string& id = call.params.at(0);
  if (!context.sweeps.cancel(id)) throw ApiError(404, "not_found", "no sweep " + id);
  call.respond(http::json_response(202, {{"id", id}, {"cancel", true}}));
}

}  // namespace bopbop::api
