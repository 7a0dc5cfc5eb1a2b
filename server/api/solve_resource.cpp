// POST /api/solve: a stateless solve.
#include "request_fields.hpp"
#include "resources.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <optional>
#include <sstream>

namespace bopbop::api {

namespace {

// A preview's client: 1 to 64 of A-Z a-z 0-9 _ - (a page picks a random one when it loads).
std::string client_id(const std::string& text) {
  const bool ok = !text.empty() && text.size() <= 64 && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!ok) throw invalid("client", "client must be 1 to 64 of A-Z a-z 0-9 _ -");
  return text;
}

ApiError superseded() { return ApiError(409, "superseded", "a newer preview from this client replaced this one"); }

ApiResponse solution_response(const Solution& solution, const Model& model, bool csv) {
  if (!csv) return http::json_response(200, solution_to_json(solution, model));
  std::ostringstream out;
  write_solution_csv(solution, model, out);
  ApiResponse response;
  response.content_type = "text/csv; charset=utf-8";
  response.body = out.str();
  return response;
}

}  // namespace

// Stateless, cold. With ?client=ID a preview: warm from the walked gait, and only the client's
// newest request is solved and answered (preview_clients.hpp).
void post_solve(ApiContext& context, Call& call) {
  const nlohmann::json body = http::json_body(call.request, false);
  const GaitParameters gait = body.is_null() ? GaitParameters{} : gait_from_json(body);
  const std::shared_ptr<const Robot> robot = context.robot();
  validate(gait, robot->model.sole);
  SolveOptions options;
  std::optional<std::string> client;
  for (const auto& [key, value] : query_of(call.request.query, {"rate", "client"})) {
    if (key == "rate") options.rate = query_number(value, "rate", SolveOptions::kRate, "Hz");
    if (key == "client") client = client_id(value);
  }
  const bool csv = accepts_csv(call.request);
  if (!client) {
    context.workers.solve(call.request, call.respond, [&context, robot, gait, options, csv] {
      return solution_response(context.workers.timed_solve(*robot, gait, options), robot->model, csv);
    });
    return;
  }
  const unsigned long request = context.previews.ask();
  context.workers.solve(call.request, call.respond, [&context, robot, gait, options, csv, client = *client, request] {
    if (!context.previews.newest(client, request)) throw superseded();  // not started
    const Solution solution = context.workers.solve_warm(*robot, gait, *context.live.status().gait, options);
    if (!context.previews.newest(client, request)) throw superseded();  // answer dropped
    return solution_response(solution, robot->model, csv);
  });
  context.previews.accept(*client, request);  // queued (429 would have thrown): older ones are stale
}

}  // namespace bopbop::api
