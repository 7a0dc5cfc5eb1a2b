#pragma once
// What the fuzz targets share: a property that must hold, and the shipped robot.
#include "reference_robot.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace bopbop::fuzz {

// A broken property ends the run with a crash, so that libFuzzer (or the replay driver) keeps
// and names the input.
inline void require(bool holds, const char* property) {
  if (holds) return;
  std::fprintf(stderr, "fuzz: broken property: %s\n", property);
  std::abort();
}

// A refusal's body is docs/api.md's error object, {"error": {"code", "message"}}.
inline void require_api_error(const std::string& body) {
  const nlohmann::json error = nlohmann::json::parse(body).at("error");
  require(error.at("code").is_string() && error.at("message").is_string(),
          "the refusal is {\"error\": {\"code\", \"message\"}}");
}

// models/bopbop.urdf and the human gait data, loaded once (the engine tests' loader).
using test_support::robot;

}  // namespace bopbop::fuzz
