#include "gait_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string_view>

namespace bopbop::study {

namespace {

const char* const kAccepted = "step_period, step_length, zmp_schedule[i].x, zmp_schedule[i].y";

// A parameter name taken apart: a field of the gait, or coordinate 'x' or 'y' of ZMP segment `segment`.
struct ParameterName {
  enum Kind { period, length, zmp } kind = period;
  std::size_t segment = 0;
  char coordinate = 'x';
};

ParameterName parse_name(const std::string& parameter) {
  if (parameter == "step_period") return {ParameterName::period};
  if (parameter == "step_length") return {ParameterName::length};
  static const std::regex zmp(R"(zmp_schedule\[(0|[1-9]\d?)\]\.([xy]))");
  std::smatch m;
  if (!std::regex_match(parameter, m, zmp))
    throw ParameterError(parameter, "unknown gait parameter '" + parameter + "' (accepted: " + kAccepted + ")");
  return {ParameterName::zmp, std::stoul(m[1].str()), m[2].str()[0]};
}

// The ZMP segment a name points to in `schedule`.
template <class Schedule>
auto& segment_of(Schedule& schedule, const ParameterName& name, const std::string& parameter) {
  if (name.segment >= schedule.size()) {
    std::ostringstream out;
    out << parameter << " names segment " << name.segment << ", but the ZMP schedule has " << schedule.size()
        << " (0 to " << schedule.size() - 1 << ")";
    throw ParameterError(parameter, out.str());
  }
  auto& segment = schedule[name.segment];
  return name.coordinate == 'x' ? segment.x : segment.y;
}

// "FROM:TO:STEP" as three numbers, each the whole of its part.
std::optional<std::array<double, 3>> range_text(const std::string& text) {
  std::array<double, 3> r{};
  std::size_t start = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::size_t end = i < 2 ? text.find(':', start) : text.size();
    if (end == std::string::npos) return std::nullopt;
    const std::optional<double> v = parse_number(std::string_view(text).substr(start, end - start));
    if (!v) return std::nullopt;
    r[i] = *v;
    start = end + 1;
  }
  return r;
}

}  // namespace

double parameter_value(const GaitParameters& gait, const std::string& parameter) {
  const ParameterName name = parse_name(parameter);
  if (name.kind == ParameterName::period) return gait.step_period;
  if (name.kind == ParameterName::length) return gait.step_length;
  return segment_of(gait.zmp_schedule, name, parameter);
}

void set_parameter(GaitParameters& gait, const std::string& parameter, double value) {
  const ParameterName name = parse_name(parameter);
  if (name.kind == ParameterName::period)
    gait.step_period = value;
  else if (name.kind == ParameterName::length)
    gait.step_length = value;
  else
    segment_of(gait.zmp_schedule, name, parameter) = value;
}

Range parameter_range(const std::string& parameter, const Sole& sole) {
  const ParameterName name = parse_name(parameter);
  if (name.kind == ParameterName::period) return GaitParameters::kPeriod;
  if (name.kind == ParameterName::length) return GaitParameters::kLength;
  const double half = 0.5 * (name.coordinate == 'x' ? sole.length : sole.width);  // m, either side of the centre
  return {-half, half};
}

const char* parameter_unit(const std::string& parameter) { return parameter == "step_period" ? "s" : "m"; }

std::vector<std::size_t> grid_shape(const GaitGrid& grid) {
  std::vector<std::size_t> shape;
  for (const GridAxis& axis : grid.axes) shape.push_back(axis.values.size());
  return shape;
}

std::vector<GaitParameters> grid_gaits(const GaitGrid& grid) {
  std::set<std::string> seen;
  std::size_t size = 1;
  for (const GridAxis& axis : grid.axes) {
    parameter_value(grid.base, axis.parameter);  // a name of the list, of a segment the base has
    if (!seen.insert(axis.parameter).second)
      throw ParameterError(axis.parameter, "the grid has two axes of " + axis.parameter);
    if (axis.values.empty()) throw ParameterError(axis.parameter, "the axis of " + axis.parameter + " has no values");
    size *= axis.values.size();
  }
  std::vector<GaitParameters> gaits(size, grid.base);
  for (std::size_t i = 0; i < size; ++i) {
    const std::vector<double> at = grid_coordinates(grid, i);
    for (std::size_t a = 0; a < grid.axes.size(); ++a) set_parameter(gaits[i], grid.axes[a].parameter, at[a]);
  }
  return gaits;
}

std::vector<double> grid_coordinates(const GaitGrid& grid, std::size_t index) {
  std::vector<double> at(grid.axes.size());
  for (std::size_t a = grid.axes.size(); a-- > 0;) {  // C order: the last axis is the fastest digit
    const std::vector<double>& values = grid.axes[a].values;
    at[a] = values[index % values.size()];
    index /= values.size();
  }
  return at;
}

std::vector<GaitParameters> sweep_grid(const GaitParameters& base, const std::string& parameter,
                                       const std::vector<double>& values) {
  return grid_gaits({base, {{parameter, values}}});
}

std::vector<double> range_values(const std::string& field, double from, double to, double step,
                                 std::size_t max_points) {
  if (!(std::isfinite(from) && std::isfinite(to) && std::isfinite(step) && step > 0 && to >= from)) {
    throw ParameterError(field, field + " must be a range FROM:TO:STEP with FROM <= TO and STEP > 0");
  }
  const double count = std::floor((to - from) / step + 1e-3) + 1;
  if (count > static_cast<double>(max_points)) {
    std::ostringstream out;
    out << field << " has " << count << " points, at most " << max_points << " are allowed";
    throw ParameterError(field, out.str());
  }
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(count));
  // from + i * step can round past `to` (0.5 + 14 * 0.05 = 1.2000000000000002): the grid's end is `to`.
  for (int i = 0; i < static_cast<int>(count); ++i) values.push_back(std::min(from + i * step, to));
  return values;
}

GridAxis axis_from_text(const std::string& parameter, const std::string& text, std::size_t max_points) {
  const auto r = range_text(text);
  if (!r) throw ParameterError(parameter, parameter + " must be FROM:TO:STEP, got '" + text + "'");
  return {parameter, range_values(parameter, (*r)[0], (*r)[1], (*r)[2], max_points)};
}

std::vector<GridAxis> zmp_axes_from_text(const std::string& field, char coordinate, const std::string& text,
                                         std::size_t max_points) {
  static const std::regex item(R"((0|[1-9]\d?)=([^,]*))");
  std::vector<GridAxis> axes;
  std::stringstream items(text);
  for (std::string part; std::getline(items, part, ',');) {
    std::smatch m;
    if (!std::regex_match(part, m, item))
      throw ParameterError(field,
                           field + " must be SEGMENT=FROM:TO:STEP[,SEGMENT=FROM:TO:STEP...], got '" + text + "'");
    axes.push_back(axis_from_text("zmp_schedule[" + m[1].str() + "]." + coordinate, m[2].str(), max_points));
  }
  if (axes.empty()) throw ParameterError(field, field + " must be SEGMENT=FROM:TO:STEP, got '" + text + "'");
  return axes;
}

}  // namespace bopbop::study
