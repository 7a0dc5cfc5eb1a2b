#pragma once
// Reading a request's fields the one way every handler does: unknown fields refused by name,
// numbers checked against their range with the engine's wording (engine/errors.hpp), the query's
// keys and the Accept header. Each refusal is an ApiError 400 naming the field.
#include "engine/errors.hpp"
#include "http/message.hpp"

#include <nlohmann/json_fwd.hpp>

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace bopbop::api {

/// ApiError 400 "invalid_parameter" naming `field`.
http::ApiError invalid(const std::string& field, const std::string& message);

/// Refuses a field of `body` that is not one of `accepted`, naming it and listing the accepted ones.
void only_fields(const nlohmann::json& body, std::initializer_list<const char*> accepted);
/// Refuses a body that lacks one of `required`.
void required_fields(const nlohmann::json& body, std::initializer_list<const char*> required);

/// `value` as a number inside `range` (in `unit`): "<field> must be a number between ..." when it is
/// not a number, check_range's message when it is out of range.
double number_in(const nlohmann::json& value, const std::string& field, const Range& range, const std::string& unit);
/// `value` as a finite number.
double finite_number(const nlohmann::json& value, const std::string& field);

/// key=value pairs of a query, in order; a key not in `accepted` is refused.
std::vector<std::pair<std::string, std::string>> query_of(const std::string& query,
                                                          std::initializer_list<const char*> accepted);
/// The text of a query parameter as a number inside `range` (parse_number: nothing but the number).
double query_number(const std::string& text, const std::string& field, const Range& range, const std::string& unit);

/// Whether the request's Accept header asks for CSV.
bool accepts_csv(const http::ApiRequest& request);

/// `text` in lower case (ASCII).
std::string lowercase(std::string text);

}  // namespace bopbop::api
