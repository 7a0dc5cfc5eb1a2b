#include "error_answers.hpp"

#include "engine/errors.hpp"

namespace bopbop::api {

using http::ApiError;
using http::error_response;

http::ApiResponse answer_for(const std::exception_ptr& error, const http::RequestLine& request) {
  try {
    std::rethrow_exception(error);
  } catch (const ApiError& e) {
    return error_response(e);
  } catch (const ParameterError& e) {
    return error_response(ApiError(400, "invalid_parameter", e.what(), e.field()));
  } catch (const InfeasibleGait& e) {
    return error_response(ApiError(422, "infeasible", e.what()));
  } catch (const MailboxFull& e) {
    return error_response(ApiError::busy(503, "mailbox_full", e.what(), 1));
  } catch (const std::exception& e) {
    return http::internal_error_response(request, e.what());
  } catch (...) {
    return http::internal_error_response(request, "an exception that is not a std::exception");
  }
}

}  // namespace bopbop::api
