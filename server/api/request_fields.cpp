#include "request_fields.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <sstream>

namespace bopbop::api {

using nlohmann::json;

http::ApiError invalid(const std::string& field, const std::string& message) {
  return http::ApiError(400, "invalid_parameter", message, field);
}

void only_fields(const json& body, std::initializer_list<const char*> accepted) {
  for (const auto& item : body.items()) {
    if (std::any_of(accepted.begin(), accepted.end(), [&](const char* a) { return item.key() == a; })) continue;
    std::string list;
    for (const char* a : accepted) list += (list.empty() ? "" : ", ") + std::string(a);
    throw invalid(item.key(), "unknown field " + item.key() + " (accepted: " + list + ")");
  }
}

void required_fields(const json& body, std::initializer_list<const char*> required) {
  for (const char* field : required)
    if (!body.contains(field)) throw invalid(field, std::string(field) + " is required");
}

double number_in(const json& value, const std::string& field, const Range& range, const std::string& unit) {
  if (!value.is_number())
    throw invalid(field, field + " must be a number " + range_text(range, unit) + ", got " + value.type_name());
  try {
    return check_range(field, value.get<double>(), range, unit);
  } catch (const ParameterError& e) {
    throw invalid(field, e.what());
  }
}

double finite_number(const json& value, const std::string& field) {
  if (!value.is_number()) throw invalid(field, field + " must be a number, got " + value.type_name());
  if (!std::isfinite(value.get<double>())) throw invalid(field, field + " must be finite");
  return value.get<double>();
}

std::vector<std::pair<std::string, std::string>> query_of(const std::string& query,
                                                          std::initializer_list<const char*> accepted) {
  std::vector<std::pair<std::string, std::string>> pairs;
  std::istringstream in(query);
  for (std::string item; std::getline(in, item, '&');) {
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq), value = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (std::none_of(accepted.begin(), accepted.end(), [&](const char* a) { return key == a; }))
      throw invalid(key, "unknown query parameter " + key);
    pairs.emplace_back(key, value);
  }
  return pairs;
}

double query_number(const std::string& text, const std::string& field, const Range& range, const std::string& unit) {
  const std::optional<double> value = parse_number(text);
  if (!value || !range.contains(*value))
    throw invalid(field, field + " must be a number " + range_text(range, unit) + ", got '" + text + "'");
  return *value;
}

bool accepts_csv(const http::ApiRequest& request) {
  return lowercase(request.accept).find("text/csv") != std::string::npos;
}

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

}  // namespace bopbop::api
