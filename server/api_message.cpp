#include "api_message.hpp"

#include "director.hpp"
#include "solver.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::server {

ApiResponse json_response(int status, const nlohmann::json& body) {
  ApiResponse response;
  response.status = status;
  response.body = body.dump();
  return response;
}

ApiResponse error_response(const ApiError& error) {
  nlohmann::json detail = {{"code", error.code()}, {"message", error.what()}};
  if (!error.field().empty()) detail["field"] = error.field();
  return json_response(error.status(), {{"error", detail}});
}

ApiResponse response_for_exception(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const ApiError& e) {
    return error_response(e);
  } catch (const ParameterError& e) {
    return error_response(ApiError(400, "invalid_parameter", e.what(), e.field()));
  } catch (const InfeasibleGait& e) {
    return error_response(ApiError(422, "infeasible", e.what()));
  } catch (const MailboxFull& e) {
    return error_response(ApiError(503, "mailbox_full", e.what()));
  } catch (const std::exception& e) {
    return error_response(ApiError(500, "internal_error", e.what()));
  }
}

}  // namespace bopbop::server
