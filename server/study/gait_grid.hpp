#pragma once
// Grids of gaits of any dimension: a product of axes over a base gait, each axis one gait
// parameter and the values it takes. The parameters a grid (and the optimiser) may vary are the
// paper's gait parameters and the ZMP schedule's points:
//   step_period (s), step_length (m), zmp_schedule[i].x and zmp_schedule[i].y (m, support-foot frame).
// The grid's points are in C order (the last axis varies fastest), the order numpy reshapes to.
#include "engine/gait.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace bopbop::study {

/// One axis of a grid: a gait parameter (a name above) and its values, in order.
struct GridAxis {
  std::string parameter;
  std::vector<double> values;  // in the parameter's unit (s or m)
};

/// The product of `axes` over `base`: every other field of a point is the base's.
struct GaitGrid {
  GaitParameters base;
  std::vector<GridAxis> axes;  // the first varies slowest
};

/// The value of `parameter` in `gait` (s or m).
/// @throws ParameterError naming `parameter` when it is not a name above, or names a segment the
///   schedule does not have.
double parameter_value(const GaitParameters& gait, const std::string& parameter);
/// Sets `parameter` of `gait` to `value` (s or m), unchecked against its range (validate() does that).
/// @throws ParameterError as parameter_value().
void set_parameter(GaitParameters& gait, const std::string& parameter, double value);
/// The values `parameter` may take on a body with `sole`: kPeriod (s), kLength (m), or the sole's
/// half length or width either side of its centre (m).
/// @throws ParameterError naming `parameter` when it is not a name above.
Range parameter_range(const std::string& parameter, const Sole& sole);
/// "s" for step_period, "m" for the others.
const char* parameter_unit(const std::string& parameter);

/// The number of values along each axis.
std::vector<std::size_t> grid_shape(const GaitGrid& grid);
/// The points of the grid, in C order: the base with each axis' value set.
/// @throws ParameterError naming an axis' parameter when it is not a name above, names a segment
///   the base does not have, appears twice, or has no values.
std::vector<GaitParameters> grid_gaits(const GaitGrid& grid);
/// The values of the axes at point `index` of the C order (index < the product of the shape).
std::vector<double> grid_coordinates(const GaitGrid& grid, std::size_t index);

/// The grid of a one-parameter sweep: `values` of one parameter over a base gait.
std::vector<GaitParameters> sweep_grid(const GaitParameters& base, const std::string& parameter,
                                       const std::vector<double>& values);
/// A:B:STEP inclusive of B (within a thousandth of STEP).
/// @throws ParameterError naming `field`: not a range with FROM <= TO and STEP > 0, or more than
///   `max_points` values.
std::vector<double> range_values(const std::string& field, double from, double to, double step, std::size_t max_points);
/// An axis from its text form, "FROM:TO:STEP" (range_values()).
/// @throws ParameterError naming `parameter`: text that is not three numbers separated by ':', or
///   as range_values().
GridAxis axis_from_text(const std::string& parameter, const std::string& text, std::size_t max_points);
/// Axes of the ZMP points from their text form, "I=FROM:TO:STEP[,I=FROM:TO:STEP...]": the
/// `coordinate` ('x' or 'y') of segment I over each range.
/// @throws ParameterError naming `field` for an item that is not I=range, or as axis_from_text().
std::vector<GridAxis> zmp_axes_from_text(const std::string& field, char coordinate, const std::string& text,
                                         std::size_t max_points);

}  // namespace bopbop::study
