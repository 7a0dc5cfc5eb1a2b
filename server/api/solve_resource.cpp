// POST /api/solve: a stateless solve.
#include "request_fields.hpp"
#include "resources.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <sstream>

namespace bopbop::api {

void post_solve(ApiContext& context, Call& call) {
  const nlohmann::json body = http::json_body(call.request, false);
  const GaitParameters gait = body.is_null() ? GaitParameters{} : gait_from_json(body);
  validate(gait, context.robot.model.sole);
  SolveOptions options;
  for (const auto& [key, value] : query_of(call.request.query, {"rate"}))
    options.rate = query_number(value, "rate", SolveOptions::kRate, "Hz");
  const bool csv = accepts_csv(call.request);
  context.workers.solve(call.request, call.respond, [&context, gait, options, csv] {
    const Solution solution = context.workers.timed_solve(gait, options);
    if (!csv) return http::json_response(200, solution_to_json(solution, context.robot.model));
    std::ostringstream out;
    write_solution_csv(solution, context.robot.model, out);
    ApiResponse response;
    response.content_type = "text/csv; charset=utf-8";
    response.body = out.str();
    return response;
  });
}

}  // namespace bopbop::api
