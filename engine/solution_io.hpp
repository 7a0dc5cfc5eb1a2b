#pragma once
// JSON and CSV forms of gait parameters and solved gaits (api.md). nlohmann-json stays in
// solution_io.cpp: this header only declares.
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
