// POST and GET /api/sweeps, GET and DELETE /api/sweeps/{id}: sweep jobs over a grid of one axis
// ({"parameter", "from", "to", "step"}) or more ({"grid": [axis, ...]}).
#include "request_fields.hpp"
#include "resources.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

using nlohmann::json;

namespace {

// Every parameter a grid can have: step period, step length, and x and y of each ZMP segment.
constexpr std::size_t kMaxAxes = 2 + 2 * GaitParameters::kMaxSegments;

// One axis, {"parameter", "from", "to", "step"}, its fields named with `prefix` ("" or "grid[1].").
study::GridAxis axis_of(const json& item, const std::string& prefix, const ApiContext& context,
                        const GaitParameters& base) {
  if (!item.is_object()) throw invalid(prefix.substr(0, prefix.size() - 1), "a grid axis must be an object");
  required_fields(item, {"parameter", "from", "to", "step"});
  const std::string parameter = item.at("parameter").is_string() ? item.at("parameter").get<std::string>() : "";
  Range range{};
  try {
    range = study::parameter_range(parameter, context.robot()->model.sole);
    study::parameter_value(base, parameter);  // a segment the schedule has
  } catch (const ParameterError& e) {
    throw invalid(prefix + "parameter", e.what());
  }
  const char* unit = study::parameter_unit(parameter);
  const double from = number_in(item.at("from"), prefix + "from", range, unit);
  const double to = number_in(item.at("to"), prefix + "to", range, unit);
  const double step = number_in(item.at("step"), prefix + "step", {1e-6, range.max - range.min}, unit);
  return {parameter, study::range_values(prefix + "step", from, to, step, context.limits.sweep_points)};
}

std::vector<study::GridAxis> axes_of(const json& body, const ApiContext& context, const GaitParameters& base) {
  if (!body.contains("grid")) {
    return {axis_of(body, "", context, base)};
  }
  for (const char* field : {"parameter", "from", "to", "step"})
    if (body.contains(field)) throw invalid(field, std::string(field) + " belongs in an axis of grid: give one form");
  const json& grid = body.at("grid");
  if (!grid.is_array() || grid.empty() || grid.size() > kMaxAxes)
    throw invalid("grid",
                  "grid must be an array of 1 to " + std::to_string(kMaxAxes) + " axes {parameter, from, to, step}");
  std::vector<study::GridAxis> axes;
  std::size_t points = 1;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const json& item = grid[i];
    if (item.is_object()) only_fields(item, {"parameter", "from", "to", "step"});
    axes.push_back(axis_of(item, "grid[" + std::to_string(i) + "].", context, base));
    points *= axes.back().values.size();
    if (points > context.limits.sweep_points)
      throw invalid("grid", "the grid has more than " + std::to_string(context.limits.sweep_points) +
                                " points (the product of its axes' lengths), at most that many are allowed");
  }
  return axes;
}

}  // namespace

GaitParameters gait_over_latest(const ApiContext& context, const json& body) {
  const json gait = body.value("gait", json::object());
  if (!gait.is_object())
    throw invalid("gait", "gait must be an object of gait parameters (a partial one keeps the live gait's)");
  GaitParameters base = gait_from_json(gait, latest_gait(context)->gait);
  validate(base, context.robot()->model.sole);
  return base;
}

void post_sweep(ApiContext& context, Call& call) {
  const json body = http::json_body(call.request, true);
  only_fields(body, {"parameter", "from", "to", "step", "grid", "gait"});
  study::GaitGrid grid;
  grid.base = gait_over_latest(context, body);
  grid.axes = axes_of(body, context, grid.base);
  try {
    study::grid_gaits(grid);
  } catch (const ParameterError& e) {  // an axis twice
    throw invalid("grid", e.what());
  }
  const std::string id = context.sweeps.start(context.robot(), grid);
  std::size_t total = 1;
  for (const study::GridAxis& axis : grid.axes) total *= axis.values.size();
  ApiResponse response =
      http::json_response(202, {{"id", id}, {"state", "running"}, {"total", total}, {"href", "/api/sweeps/" + id}});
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
