#pragma once
// JSON and CSV forms of gait parameters and solved gaits (api.md). nlohmann-json stays in
// solution_io.cpp: this header only declares.
#include "solution.hpp"

#include <nlohmann/json_fwd.hpp>

#include <iosfwd>

namespace bopbop {

// Gait parameters from JSON. Fields absent from `j` keep their value in `base` (a partial body);
// unknown fields, wrong types and bad values throw ParameterError naming the field. The result
// is not yet validated against the ranges and the sole: call validate().
GaitParameters gait_from_json(const nlohmann::json& j, const GaitParameters& base = {});
nlohmann::json gait_to_json(const GaitParameters& gait);
nlohmann::json summary_to_json(const Summary& summary);
nlohmann::json solution_to_json(const Solution& solution, const Model& model);

// One row per sample, one column per quantity and joint (q:right_knee_pitch, ...), the summary
// as '#' lines on top.
void write_solution_csv(const Solution& solution, const Model& model, std::ostream& out);

// The summary's fields, in the order of the CSV forms.
extern const std::vector<const char*> kSummaryFields;
void write_summary_csv_row(const Summary& summary, std::ostream& out);

}  // namespace bopbop
