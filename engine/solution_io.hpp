#pragma once
// JSON and CSV forms of gait parameters and solved gaits (api.md). nlohmann-json stays in
// solution_io.cpp: this header only declares.
#include "body.hpp"
#include "model_mismatch.hpp"
#include "solution.hpp"

#include <nlohmann/json_fwd.hpp>

#include <iosfwd>

namespace bopbop {

/// Gait parameters from JSON (s, m; api.md). Fields absent from `j` keep their value in `base` (a
/// partial body); a "zmp_schedule" given replaces the whole schedule, each segment's "y" 0 when
/// absent. The result is not yet validated against the ranges and the sole: call validate().
/// @throws ParameterError naming the field ("" when `j` is not an object): an unknown field, a
///   value of the wrong type, a schedule that is not an array of objects, or a segment without
///   "until" or "x".
GaitParameters gait_from_json(const nlohmann::json& j, const GaitParameters& base = {});
/// {step_period (s), step_length (m), zmp_schedule: [{until, x, y (m)}]}. Throws nothing of its own.
nlohmann::json gait_to_json(const GaitParameters& gait);
/// A body (api.md "Body") from {height (m), mass (kg), hip_width, foot_length, foot_width (m),
/// trunk_mass_share}: the fields given replace `base`'s, null clears an optional one (back to
/// Winter's proportion). Not validated: body_urdf() does it, with the ranges.
/// @throws ParameterError naming the field ("" when `j` is not an object): an unknown field, or
///   a value that is not a number (or null, for the optional ones).
BodyParameters body_from_json(const nlohmann::json& j, const BodyParameters& base = {});
/// {height, mass} and the optional fields that are set. Throws nothing of its own.
nlohmann::json body_to_json(const BodyParameters& body);
/// A model mismatch (api.md "Model uncertainty") from [{link, mass_scale, inertia_scale,
/// com_shift: [x, y, z] (m)}]: mass_scale 1 and com_shift 0 when absent, inertia_scale
/// mass_scale's (the same shape, denser). Not validated: mismatched() does it, with the ranges.
/// @throws ParameterError naming "mismatch" (not an array), "mismatch[i]" (not an object) or its
///   field: unknown, missing link, a value of the wrong type, com_shift not three numbers.
ModelMismatch mismatch_from_json(const nlohmann::json& j);
/// [{link, mass_scale, inertia_scale, com_shift}]. Throws nothing of its own.
nlohmann::json mismatch_to_json(const ModelMismatch& mismatch);
struct SensorNoise;         // sensors.hpp
struct ControllerSettings;  // controller_port.hpp

/// The sensors' noise (api.md, "WebSocket: /controller"): {encoder_angle, encoder_rate,
/// encoder_resolution, cop, normal_force, imu_angle, imu_rate, imu_rate_bias: [x, y, z], seed},
/// each optional (0, and seed 1, when absent). Not validated: Sensors and validate() do it.
/// @throws ParameterError naming "noise" (not an object) or "noise.<field>": unknown, not a
///   number, imu_rate_bias not three numbers, seed not a whole number from 0 to 2^64 - 1.
SensorNoise noise_from_json(const nlohmann::json& j);
/// Every field of `noise`. Throws nothing of its own.
nlohmann::json noise_to_json(const SensorNoise& noise);
/// An external controller's terms (api.md, "WebSocket: /controller", its hello): {rate (Hz), timing
/// ("lock-step" or "real-time"), on_miss ("hold" or "built-in"), feedback, noise}, each optional.
/// Not validated: validate(ControllerSettings) does it, with the ranges.
/// @throws ParameterError naming the field: a value of the wrong type, a timing or on_miss of
///   neither name, the noise as noise_from_json().
ControllerSettings controller_settings_from_json(const nlohmann::json& j);
/// Every field of `settings`. Throws nothing of its own.
nlohmann::json controller_settings_to_json(const ControllerSettings& settings);
/// "converged" and every kSummaryFields entry, in the units of Summary.
nlohmann::json summary_to_json(const Summary& summary);
/// The solved gait of api.md: gait, summary, support foot, frame, the joint names of `model`
/// (actuated order) and the samples. Throws nothing of its own.
nlohmann::json solution_to_json(const Solution& solution, const Model& model);

/// One row per sample, one column per quantity and joint (q:right_knee_pitch, ...), the summary
/// as '#' lines on top; SI units, positions in the support-foot frame. Errors are `out`'s state.
void write_solution_csv(const Solution& solution, const Model& model, std::ostream& out);
/// The column names of write_solution_csv()'s rows, comma-separated, without the line's end:
/// t, then q, qd, qdd, torque and power of each joint, zmp_x, zmp_y, com_x..z, pen_x..z.
void write_samples_csv_columns(const Model& model, std::ostream& out);

/// The summary's fields, in the order of the CSV forms.
extern const std::vector<const char*> kSummaryFields;
/// The kSummaryFields values of `summary`, comma-separated, with no line end.
void write_summary_csv_row(const Summary& summary, std::ostream& out);

}  // namespace bopbop
