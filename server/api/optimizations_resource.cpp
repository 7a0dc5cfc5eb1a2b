// POST and GET /api/optimizations, GET and DELETE /api/optimizations/{id}: searches for the
// cheapest gait (study/gait_optimizer.hpp) as jobs.
#include "request_fields.hpp"
#include "resources.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

using nlohmann::json;

namespace {

// vary: ["step_period", {"parameter": "zmp_schedule[1].x", "min": -0.03, "max": 0.03}, ...]; a
// bound left out is the parameter's whole accepted range.
std::vector<study::SearchBound> bounds_of(const json& vary, const Sole& sole) {
  if (!vary.is_array() || vary.empty())
    throw invalid("vary", "vary must be an array of parameters to search, names or {parameter, min, max}");
  std::vector<study::SearchBound> bounds;
  for (std::size_t i = 0; i < vary.size(); ++i) {
    const std::string field = "vary[" + std::to_string(i) + "]";
    const json& item = vary[i];
    const json& name = item.is_object() ? item.value("parameter", json()) : item;
    if (!name.is_string()) throw invalid(field, field + " must be a parameter's name or {parameter, min, max}");
    if (item.is_object()) only_fields(item, {"parameter", "min", "max"});
    try {
      study::SearchBound bound = study::full_bound(name.get<std::string>(), sole);
      if (item.is_object() && item.contains("min")) bound.min = finite_number(item.at("min"), field + ".min");
      if (item.is_object() && item.contains("max")) bound.max = finite_number(item.at("max"), field + ".max");
      bounds.push_back(bound);
    } catch (const ParameterError& e) {
      throw invalid(field + ".parameter", e.what());
    }
  }
  return bounds;
}

study::OptimizeOptions options_of(const json& body, const ApiContext& context) {
  study::OptimizeOptions options;
  required_fields(body, {"vary"});
  options.vary = bounds_of(body.at("vary"), context.robot()->model.sole);
  const json criterion = body.value("criterion", json("energy_per_metre"));
  try {
    options.criterion = study::criterion_from_name(criterion.is_string() ? criterion.get<std::string>() : "");
  } catch (const ParameterError& e) {
    throw invalid("criterion", e.what());
  }
  if (body.contains("speed") && !body.at("speed").is_null())
    options.speed = number_in(body.at("speed"), "speed", study::kSpeed, "m/s");
  const Range evaluations{1.0, static_cast<double>(context.limits.optimization_evaluations)};
  if (body.contains("max_evaluations")) {
    const json& value = body.at("max_evaluations");
    if (!value.is_number_integer())
      throw invalid("max_evaluations", "max_evaluations must be a whole number " + range_text(evaluations, ""));
    options.max_evaluations = static_cast<int>(number_in(value, "max_evaluations", evaluations, ""));
  }
  if (body.contains("tolerance"))
    options.tolerance = number_in(body.at("tolerance"), "tolerance", study::OptimizeOptions::kTolerance, "");
  return options;
}

}  // namespace

void post_optimization(ApiContext& context, Call& call) {
  const json body = http::json_body(call.request, true);
  only_fields(body, {"vary", "criterion", "speed", "gait", "max_evaluations", "tolerance"});
  const GaitParameters start = gait_over_latest(context, body);
  study::OptimizeOptions options = options_of(body, context);
  study::check_search(start, options, context.robot()->model.sole);  // a bad bound is 400 now, not a failed job
  const std::string id = context.optimizations.start(context.robot(), start, std::move(options));
  ApiResponse response =
      http::json_response(202, {{"id", id}, {"state", "running"}, {"href", "/api/optimizations/" + id}});
  response.headers.emplace_back("Location", "/api/optimizations/" + id);
  call.respond(std::move(response));
}

void list_optimizations(ApiContext& context, Call& call) {
  call.respond(http::json_response(200, context.optimizations.list()));
}

void get_optimization(ApiContext& context, Call& call) {
  const std::string& id = call.params.at(0);
  const auto body = context.optimizations.describe(id);
  if (!body) throw ApiError(404, "not_found", "no optimization " + id);
  call.respond(http::json_response(200, *body));
}

void delete_optimization(ApiContext& context, Call& call) {
  const std::string& id = call.params.at(0);
  if (!context.optimizations.cancel(id)) throw ApiError(404, "not_found", "no optimization " + id);
  call.respond(http::json_response(202, {{"id", id}, {"cancel", true}}));
}

}  // namespace bopbop::api
