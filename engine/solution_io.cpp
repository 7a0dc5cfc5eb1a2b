#include "solution_io.hpp"

#include "controller_port.hpp"
#include "sensors.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iomanip>
#include <iterator>
#include <ostream>

namespace bopbop {

using nlohmann::json;

namespace {

double number_field(const json& j, const std::string& field) {
  if (!j.is_number()) throw ParameterError(field, field + " must be a number, got " + std::string(j.type_name()));
  return j.get<double>();
}

ZmpSchedule schedule_from_json(const json& j) {
  if (!j.is_array()) throw ParameterError("zmp_schedule", "zmp_schedule must be an array of {until, x, y}");
  ZmpSchedule schedule;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string name = "zmp_schedule[" + std::to_string(i) + "]";
    const json& item = j[i];
    if (!item.is_object()) throw ParameterError(name, name + " must be an object {until, x, y}");
    ZmpSegment seg;
    seg.y = 0.0;
    bool has_until = false, has_x = false;
    for (const auto& [key, value] : item.items()) {
      if (key == "until") {
        seg.until = number_field(value, name + ".until");
        has_until = true;
      } else if (key == "x") {
        seg.x = number_field(value, name + ".x");
        has_x = true;
      } else if (key == "y")
        seg.y = number_field(value, name + ".y");
      else {
        const std::string field = name + "." + key;
        throw ParameterError(field, "unknown field " + field + " (accepted: until, x, y)");
      }
    }
    if (!has_until) throw ParameterError(name + ".until", name + ".until is required");
    if (!has_x) throw ParameterError(name + ".x", name + ".x is required");
    schedule.push_back(seg);
  }
  return schedule;
}

json joint_columns(const std::vector<JointValues>& rows) {
  json out = json::array();
  for (const JointValues& r : rows) out.push_back(r);
  return out;
}

}  // namespace

GaitParameters gait_from_json(const json& j, const GaitParameters& base) {
  if (!j.is_object()) throw ParameterError("", "the gait must be a JSON object");
  GaitParameters gait = base;
  for (const auto& [key, value] : j.items()) {
    if (key == "step_period")
      gait.step_period = number_field(value, key);
    else if (key == "step_length")
      gait.step_length = number_field(value, key);
    else if (key == "zmp_schedule")
      gait.zmp_schedule = schedule_from_json(value);
    else
      throw ParameterError(key, "unknown field " + key + " (accepted: step_period, step_length, zmp_schedule)");
  }
  return gait;
}

json gait_to_json(const GaitParameters& gait) {
  json schedule = json::array();
  for (const ZmpSegment& s : gait.zmp_schedule) schedule.push_back({{"until", s.until}, {"x", s.x}, {"y", s.y}});
  return {{"step_period", gait.step_period}, {"step_length", gait.step_length}, {"zmp_schedule", schedule}};
}

BodyParameters body_from_json(const json& j, const BodyParameters& base) {
  if (!j.is_object()) throw ParameterError("", "the body must be a JSON object");
  BodyParameters body = base;
  const std::pair<const char*, std::optional<double> BodyParameters::*> optional[] = {
      {"hip_width", &BodyParameters::hip_width},
      {"foot_length", &BodyParameters::foot_length},
      {"foot_width", &BodyParameters::foot_width},
      {"trunk_mass_share", &BodyParameters::trunk_mass_share}};
  for (const auto& [key, value] : j.items()) {
    if (key == "height") {
      body.height = number_field(value, key);
      continue;
    }
    if (key == "mass") {
      body.mass = number_field(value, key);
      continue;
    }
    const auto* field =
        std::find_if(std::begin(optional), std::end(optional), [&key = key](const auto& f) { return key == f.first; });
    if (field == std::end(optional))
      throw ParameterError(key, "unknown field " + key +
                                    " (accepted: height, mass, hip_width, foot_length, foot_width, trunk_mass_share)");
    body.*(field->second) = value.is_null() ? std::nullopt : std::optional<double>(number_field(value, key));
  }
  return body;
}

json body_to_json(const BodyParameters& body) {
  json j = {{"height", body.height}, {"mass", body.mass}};
  if (body.hip_width) j["hip_width"] = *body.hip_width;
  if (body.foot_length) j["foot_length"] = *body.foot_length;
  if (body.foot_width) j["foot_width"] = *body.foot_width;
  if (body.trunk_mass_share) j["trunk_mass_share"] = *body.trunk_mass_share;
  return j;
}

namespace {

Vec3 vector_field(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) throw ParameterError(field, field + " must be an array of 3 numbers [x, y, z]");
  Vec3 v;
  for (int i = 0; i < 3; ++i)
    v[i] = number_field(j[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]");
  return v;
}

LinkMismatch link_mismatch_from_json(const json& j, const std::string& name) {
  if (!j.is_object())
    throw ParameterError(name, name + " must be an object {link, mass_scale, inertia_scale, com_shift}");
  LinkMismatch m;
  bool has_link = false, has_inertia = false;
  for (const auto& [key, value] : j.items()) {
    const std::string field = name + "." + key;
    if (key == "link") {
      if (!value.is_string()) throw ParameterError(field, field + " must be a link's name");
      m.link = value.get<std::string>();
      has_link = true;
    } else if (key == "mass_scale") {
      m.mass_scale = number_field(value, field);
    } else if (key == "inertia_scale") {
      m.inertia_scale = number_field(value, field);
      has_inertia = true;
    } else if (key == "com_shift") {
      m.com_shift = vector_field(value, field);
    } else {
      throw ParameterError(field, "unknown field " + field + " (accepted: link, mass_scale, inertia_scale, com_shift)");
    }
  }
  if (!has_link) throw ParameterError(name + ".link", name + ".link is required");
  if (!has_inertia) m.inertia_scale = m.mass_scale;
  return m;
}

}  // namespace

ModelMismatch mismatch_from_json(const json& j) {
  if (!j.is_array())
    throw ParameterError("mismatch", "mismatch must be an array of {link, mass_scale, inertia_scale, com_shift}");
  ModelMismatch mismatch;
  for (std::size_t i = 0; i < j.size(); ++i)
    mismatch.push_back(link_mismatch_from_json(j[i], "mismatch[" + std::to_string(i) + "]"));
  return mismatch;
}

json mismatch_to_json(const ModelMismatch& mismatch) {
  json out = json::array();
  for (const LinkMismatch& m : mismatch)
    out.push_back({{"link", m.link},
                   {"mass_scale", m.mass_scale},
                   {"inertia_scale", m.inertia_scale},
                   {"com_shift", {m.com_shift.x(), m.com_shift.y(), m.com_shift.z()}}});
  return out;
}

namespace {

// The noise's numbers, by name: what noise_from_json accepts besides imu_rate_bias and seed.
const std::pair<const char*, double SensorNoise::*> kNoiseNumbers[] = {
    {"encoder_angle", &SensorNoise::encoder_angle},
    {"encoder_rate", &SensorNoise::encoder_rate},
    {"encoder_resolution", &SensorNoise::encoder_resolution},
    {"cop", &SensorNoise::cop},
    {"normal_force", &SensorNoise::normal_force},
    {"imu_angle", &SensorNoise::imu_angle},
    {"imu_rate", &SensorNoise::imu_rate}};

}  // namespace

SensorNoise noise_from_json(const json& j) {
  if (!j.is_object()) throw ParameterError("noise", "noise must be an object of the sensors' noise");
  SensorNoise noise;
  for (const auto& [key, value] : j.items()) {
    const std::string field = "noise." + key;
    const auto number = std::find_if(std::begin(kNoiseNumbers), std::end(kNoiseNumbers),
                                     [&key = key](const auto& f) { return key == f.first; });
    if (number != std::end(kNoiseNumbers)) {
      noise.*(number->second) = number_field(value, field);
    } else if (key == "imu_rate_bias") {
      noise.imu_rate_bias = vector_field(value, field);
    } else if (key == "seed") {
      if (!value.is_number_unsigned() && !(value.is_number_integer() && value.get<std::int64_t>() >= 0))
        throw ParameterError(field, field + " must be a whole number from 0 to 2^64 - 1");
      noise.seed = value.get<std::uint64_t>();
    } else {
      throw ParameterError(field, "unknown field " + field +
                                      " (accepted: encoder_angle, encoder_rate, encoder_resolution, cop, normal_force, "
                                      "imu_angle, imu_rate, imu_rate_bias, seed)");
    }
  }
  return noise;
}

json noise_to_json(const SensorNoise& noise) {
  json out = json::object();
  for (const auto& [name, member] : kNoiseNumbers) out[name] = noise.*member;
  out["imu_rate_bias"] = {noise.imu_rate_bias.x(), noise.imu_rate_bias.y(), noise.imu_rate_bias.z()};
  out["seed"] = noise.seed;
  return out;
}

namespace {

const char* timing_name(ControllerTiming t) { return t == ControllerTiming::lock_step ? "lock-step" : "real-time"; }
const char* on_miss_name(OnMiss m) { return m == OnMiss::hold ? "hold" : "built-in"; }

// One of two names; ParameterError naming the field otherwise.
template <typename T>
void choice_field(const json& object, const char* key, const char* a, T a_value, const char* b, T b_value, T& out) {
  if (!object.contains(key)) return;
  const json& v = object[key];
  if (v == a)
    out = a_value;
  else if (v == b)
    out = b_value;
  else
    throw ParameterError(key, std::string(key) + " must be \"" + a + "\" or \"" + b + "\", got " + v.dump());
}

}  // namespace

ControllerSettings controller_settings_from_json(const json& j) {
  ControllerSettings s;
  if (j.contains("rate")) {
    if (!j["rate"].is_number()) throw ParameterError("rate", "rate must be a number of Hz");
    s.rate = j["rate"].get<double>();
  }
  choice_field(j, "timing", "lock-step", ControllerTiming::lock_step, "real-time", ControllerTiming::real_time,
               s.timing);
  choice_field(j, "on_miss", "hold", OnMiss::hold, "built-in", OnMiss::built_in, s.on_miss);
  if (j.contains("feedback")) {
    if (!j["feedback"].is_boolean()) throw ParameterError("feedback", "feedback must be true or false");
    s.feedback = j["feedback"].get<bool>();
  }
  if (j.contains("noise")) s.noise = noise_from_json(j["noise"]);
  return s;
}

json controller_settings_to_json(const ControllerSettings& s) {
  return {{"rate", s.rate},
          {"timing", timing_name(s.timing)},
          {"on_miss", on_miss_name(s.on_miss)},
          {"feedback", s.feedback},
          {"noise", noise_to_json(s.noise)}};
}

const std::vector<const char*> kSummaryFields = {"iterations",
                                                 "residual",
                                                 "mean_power",
                                                 "peak_power",
                                                 "mean_positive_power",
                                                 "mean_signed_power",
                                                 "energy_per_step",
                                                 "energy_per_metre",
                                                 "trunk_pitch_mean",
                                                 "trunk_pitch_max",
                                                 "trunk_roll_max",
                                                 "trunk_inclination_mean",
                                                 "pen_lateral_excursion",
                                                 "pen_forward_excursion",
                                                 "zmp_deviation_max",
                                                 "evaluations",
                                                 "solve_time"};

namespace {
std::array<double, 17> summary_values(const Summary& s) {
  return {static_cast<double>(s.iterations),
          s.residual,
          s.mean_power,
          s.peak_power,
          s.mean_positive_power,
          s.mean_signed_power,
          s.energy_per_step,
          s.energy_per_metre,
          s.trunk_pitch_mean,
          s.trunk_pitch_max,
          s.trunk_roll_max,
          s.trunk_inclination_mean,
          s.pen_lateral_excursion,
          s.pen_forward_excursion,
          s.zmp_deviation_max,
          static_cast<double>(s.evaluations),
          s.solve_time};
}
}  // namespace

json summary_to_json(const Summary& s) {
  json out = {{"converged", s.converged}};
  const auto values = summary_values(s);
  for (std::size_t i = 0; i < kSummaryFields.size(); ++i) out[kSummaryFields[i]] = values[i];
  out["iterations"] = s.iterations;
  out["evaluations"] = s.evaluations;
  return out;
}

void write_summary_csv_row(const Summary& s, std::ostream& out) {
  const auto values = summary_values(s);
  out << std::setprecision(10);
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? "," : "") << values[i];
}

json solution_to_json(const Solution& sol, const Model& model) {
  json joints = json::array();
  for (const Joint& j : model.joints) joints.push_back(j.name);
  const Samples& s = sol.samples;
  json samples = {{"t", s.t},
                  {"q", joint_columns(s.q)},
                  {"qd", joint_columns(s.qd)},
                  {"qdd", joint_columns(s.qdd)},
                  {"torque", joint_columns(s.torque)},
                  {"power", joint_columns(s.power)},
                  {"zmp", s.zmp},
                  {"com", s.com},
                  {"pen", s.pen}};
  return {{"gait", gait_to_json(sol.gait)},
          {"summary", summary_to_json(sol.summary)},
          {"support_foot", side_name(sol.support)},
          {"frame", "support_foot"},
          {"joints", joints},
          {"samples", samples}};
}

void write_samples_csv_columns(const Model& model, std::ostream& out) {
  out << "t";
  for (const char* quantity : {"q", "qd", "qdd", "torque", "power"})
    for (const Joint& j : model.joints) out << "," << quantity << ":" << j.name;
  out << ",zmp_x,zmp_y,com_x,com_y,com_z,pen_x,pen_y,pen_z";
}

void write_solution_csv(const Solution& sol, const Model& model, std::ostream& out) {
  const Summary& sm = sol.summary;
  const auto values = summary_values(sm);
  out << std::setprecision(10);
  out << "# bopbop solve: step_period " << sol.gait.step_period << " s, step_length " << sol.gait.step_length
      << " m, support_foot " << side_name(sol.support) << ", positions in the support-foot frame\n";
  out << "# converged " << (sm.converged ? "true" : "false") << "\n";
  for (std::size_t i = 0; i < values.size(); ++i) out << "# " << kSummaryFields[i] << " " << values[i] << "\n";
  write_samples_csv_columns(model, out);
  out << "\n";
  const Samples& s = sol.samples;
  for (std::size_t k = 0; k < s.size(); ++k) {
    out << s.t[k];
    for (const auto* rows : {&s.q, &s.qd, &s.qdd, &s.torque, &s.power})
      for (double v : (*rows)[k]) out << "," << v;
    out << "," << s.zmp[k][0] << "," << s.zmp[k][1];
    for (double v : s.com[k]) out << "," << v;
    for (double v : s.pen[k]) out << "," << v;
    out << "\n";
  }
}

}  // namespace bopbop
