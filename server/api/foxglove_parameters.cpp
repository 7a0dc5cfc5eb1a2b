#include "foxglove_parameters.hpp"

#include "request_fields.hpp"

#include "engine/solution_io.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace bopbop::api {

namespace {

using nlohmann::json;

constexpr const char* kGait = "/gait/";
constexpr const char* kSim = "/sim/";
constexpr std::array<const char*, 3> kGaitFields{"step_period", "step_length", "zmp_schedule"};
constexpr std::array<const char*, 2> kSimFields{"speed", "paused"};

template <std::size_t N>
bool has(const std::array<const char*, N>& fields, const std::string& name) {
  return std::any_of(fields.begin(), fields.end(), [&name](const char* f) { return name == f; });
}

// The field `name` sets when it starts with `prefix` and names one of `fields`, else "".
template <std::size_t N>
std::string field_of(const std::string& name, const char* prefix, const std::array<const char*, N>& fields) {
  const std::size_t length = std::strlen(prefix);
  if (name.compare(0, length, prefix) != 0 || !has(fields, name.substr(length))) return "";
  return name.substr(length);
}

std::string all_names() {
  std::string list;
  for (const char* f : kGaitFields) list += (list.empty() ? "" : ", ") + std::string(kGait) + f;
  for (const char* f : kSimFields) list += std::string(", ") + kSim + f;
  return list;
}

json parameter(const std::string& name, json value) {
  json p{{"name", name}, {"value", std::move(value)}};
  if (p["value"].is_number()) p["type"] = "float64";  // so that 1 stays a float when edited
  return p;
}

}  // namespace

json parameter_values(const GaitParameters& gait, const SimStatus& status, const std::vector<std::string>& names,
                      const json& accepted) {
  const json gait_json = gait_to_json(gait);
  json all = json::array();
  for (const char* f : kGaitFields) all.push_back(parameter(kGait + std::string(f), gait_json.at(f)));
  all.push_back(parameter(kSim + std::string("speed"), status.speed));
  all.push_back(parameter(kSim + std::string("paused"), status.paused));
  for (json& p : all)
    if (accepted.contains(p["name"].get<std::string>()))
      p = parameter(p["name"], accepted[p["name"].get<std::string>()]);
  if (names.empty()) return all;
  json wanted = json::array();
  for (const json& p : all)
    if (std::find(names.begin(), names.end(), p["name"].get<std::string>()) != names.end()) wanted.push_back(p);
  return wanted;
}

json ParameterBodies::values() const {
  json values = json::object();
  for (const auto& item : gait.items()) values[kGait + item.key()] = item.value();
  for (const auto& item : sim.items()) values[kSim + item.key()] = item.value();
  return values;
}

ParameterBodies parameter_bodies(const json& parameters) {
  if (!parameters.is_array()) throw invalid("parameters", "parameters must be an array of {name, value}");
  ParameterBodies bodies;
  for (const json& p : parameters) {
    if (!p.is_object() || !p.contains("name") || !p["name"].is_string())
      throw invalid("parameters", "each parameter must be an object with a name and a value");
    const std::string name = p["name"].get<std::string>();
    const std::string gait = field_of(name, kGait, kGaitFields), sim = field_of(name, kSim, kSimFields);
    if (gait.empty() && sim.empty())
      throw invalid(name, "unknown parameter " + name + " (the parameters: " + all_names() + ")");
    if (!p.contains("value") || p["value"].is_null()) throw invalid(name, name + " cannot be unset: give a value");
    if (gait.empty())
      bodies.sim[sim] = p["value"];
    else
      bodies.gait[gait] = p["value"];
  }
  return bodies;
}

std::string parameter_of_field(const std::string& field) {
  const std::string name = field.substr(0, field.find_first_of("[."));  // zmp_schedule[0].until: zmp_schedule
  if (has(kGaitFields, name)) return kGait + field;
  if (has(kSimFields, name)) return kSim + field;
  return field;
}

}  // namespace bopbop::api
