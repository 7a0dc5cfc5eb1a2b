#include "study_io.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <ostream>

namespace bopbop::study {

using nlohmann::json;

namespace {

json result_json(const std::vector<GridAxis>& axes, const SweepResult& r, std::size_t index) {
  json item = {{"gait", gait_to_json(r.gait)}};
  if (!axes.empty()) {
    const std::vector<double> at = grid_coordinates({r.gait, axes}, index);
    json coordinates = json::object();
    for (std::size_t a = 0; a < axes.size(); ++a) coordinates[axes[a].parameter] = at[a];
    item["coordinates"] = coordinates;
  }
  if (r.solution) {
    item["summary"] = summary_to_json(r.solution->summary);
  } else {
    item["error"] = {{"code", r.error_code}, {"message", r.error_message}};
    if (!r.error_field.empty()) item["error"]["field"] = r.error_field;
  }
  return item;
}

std::string csv_quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The axes with a column of their own: those of the ZMP points (step_period and step_length always have one).
std::vector<std::string> zmp_columns(const std::vector<GridAxis>& axes) {
  std::vector<std::string> columns;
  for (const GridAxis& axis : axes)
    if (axis.parameter != "step_period" && axis.parameter != "step_length") columns.push_back(axis.parameter);
  return columns;
}

json point_json(const Solution& solution, double value) {
  return {{"gait", gait_to_json(solution.gait)}, {"value", value}, {"summary", summary_to_json(solution.summary)}};
}

json varied_values(const std::vector<SearchBound>& bounds, const GaitParameters& gait) {
  json point = json::object();
  for (const SearchBound& b : bounds) point[b.parameter] = parameter_value(gait, b.parameter);
  return point;
}

}  // namespace

json sweep_json(const std::vector<GridAxis>& axes, const std::vector<SweepResult>& results) {
  json axes_json = json::array();
  for (const GridAxis& axis : axes) axes_json.push_back({{"parameter", axis.parameter}, {"values", axis.values}});
  json list = json::array();
  for (std::size_t i = 0; i < results.size(); ++i)
    if (!results[i].skipped()) list.push_back(result_json(axes, results[i], i));
  return {{"axes", axes_json}, {"results", list}};
}

void write_sweep_csv(const std::vector<GridAxis>& axes, const std::vector<SweepResult>& results, std::ostream& out) {
  const std::vector<std::string> zmp = zmp_columns(axes);
  out << "step_period,step_length";
  for (const std::string& column : zmp) out << "," << column;
  out << ",converged";
  for (const char* field : kSummaryFields) out << "," << field;
  out << ",error\n" << std::setprecision(10);
  for (const SweepResult& r : results) {
    if (r.skipped()) continue;
    out << r.gait.step_period << "," << r.gait.step_length;
    for (const std::string& column : zmp) out << "," << parameter_value(r.gait, column);
    out << "," << (r.solution ? "true" : "false") << ",";
    if (r.solution) {
      write_summary_csv_row(r.solution->summary, out);
      out << ",\n";
    } else {
      out << std::string(kSummaryFields.size(), ',') << csv_quoted(r.error_message) << "\n";  // the summary's empty
    }
  }
}

json optimization_json(const OptimizeResult& result) {
  json vary = json::array();
  for (const SearchBound& b : result.bounds)
    vary.push_back({{"parameter", b.parameter}, {"min", b.min}, {"max", b.max}});
  json path = json::array();
  for (const SearchStep& s : result.path)
    path.push_back({{"evaluations", s.evaluations},
                    {"step", s.step},
                    {"value", s.value},
                    {"point", varied_values(result.bounds, s.gait)}});
  json out = {{"criterion", criterion_name(result.criterion)},
              {"unit", criterion_unit(result.criterion)},
              {"speed", result.speed ? json(*result.speed) : json(nullptr)},
              {"vary", vary},
              {"optimum", point_json(result.optimum, result.value)},
              {"start", point_json(result.start, result.start_value)},
              {"reference", result.reference ? point_json(*result.reference, result.reference_value) : json(nullptr)},
              {"improvement", result.reference ? json(1.0 - result.value / result.reference_value) : json(nullptr)},
              {"evaluations", result.evaluations},
              {"infeasible", result.infeasible},
              {"step", result.step},
              {"stop", result.stop},
              {"path", path}};
  out["optimum"]["point"] = varied_values(result.bounds, result.optimum.gait);
  return out;
}

}  // namespace bopbop::study
