#include "json_appender.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

std::string quoted_key(const std::string& name) { return nlohmann::json(name).dump() + ":"; }

}  // namespace bopbop::api
