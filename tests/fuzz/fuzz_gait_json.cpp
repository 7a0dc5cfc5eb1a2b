// PUT /api/gait as gait_resource.cpp answers it, up to the solve: the body parsed (json_body),
// laid over the live gait (gait_from_json), validated; whatever is thrown becomes the answer
// (answer_for). A body sent as JSON may only be refused with a 400 whose body is an
// api.md error object, never a 500 or an exception out of the answer itself; a gait accepted
// must come back unchanged through its JSON text (GET /api/gait).
#include "fuzz_check.hpp"

#include "api/error_answers.hpp"
#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>

namespace bopbop::fuzz {
namespace {

bool same(const GaitParameters& a, const GaitParameters& b) {
  if (a.step_period != b.step_period || a.step_length != b.step_length) return false;
  if (a.zmp_schedule.size() != b.zmp_schedule.size()) return false;
  for (std::size_t i = 0; i < a.zmp_schedule.size(); ++i) {
    const ZmpSegment &p = a.zmp_schedule[i], &q = b.zmp_schedule[i];
    if (p.until != q.until || p.x != q.x || p.y != q.y) return false;
  }
  return true;
}

void answer_gait(const std::string& body) {
  http::ApiRequest request;
  request.method = "PUT";
  request.path = "/api/gait";
  request.content_type = "application/json";
  request.body = body;
  const GaitParameters live;  // the reference gait stands for the one walking
  const Sole& sole = robot().model.sole;
  try {
    const GaitParameters gait = gait_from_json(http::json_body(request, true), live);
    validate(gait, sole);
    const GaitParameters again = gait_from_json(nlohmann::json::parse(gait_to_json(gait).dump()), live);
    require(same(gait, again), "an accepted gait is unchanged through gait_to_json, dump and gait_from_json");
  } catch (...) {
    const http::ApiResponse answer = api::answer_for(std::current_exception(), request.line());
    require(answer.status == 400, "a refused JSON body answers 400");
    require_api_error(answer.body);
  }
}

}  // namespace
}  // namespace bopbop::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bopbop::fuzz::answer_gait(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
