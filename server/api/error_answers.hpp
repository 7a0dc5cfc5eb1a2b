#pragma once
// The answer to whatever a handler threw (docs/api.md, "Errors"): ApiError as it says,
// ParameterError 400 naming the field, InfeasibleGait 422, a full Director mailbox 503, and
// anything else 500 with the request's id (its text goes to the log only).
#include "http/message.hpp"

#include <exception>

namespace bopbop::api {

http::ApiResponse answer_for(const std::exception_ptr& error, const http::RequestLine& request);

}  // namespace bopbop::api
