#pragma once
// The JSON and CSV forms of the studies (api.md): a sweep's results with their grid coordinates,
// and a search's result. One writer for `bopbop sweep` and `bopbop optimize`, the REST jobs and
// the Python package, so that all of them give the same bytes for the same results.
#include "gait_grid.hpp"
#include "gait_optimizer.hpp"
#include "sweep_runner.hpp"

#include <nlohmann/json_fwd.hpp>

#include <iosfwd>
#include <vector>

namespace bopbop::study {

/// {"axes": [{"parameter", "values"}], "results": [{"coordinates": {parameter: value}, "gait",
/// "summary"} or {..., "error": {"code", "message"[, "field"]}}]}: `results[i]` is point i of the
/// grid of `axes` (C order; no "coordinates" when there are no axes). Skipped points are left out.
nlohmann::json sweep_json(const std::vector<GridAxis>& axes, const std::vector<SweepResult>& results);
/// One row per point: step_period, step_length, the values of the ZMP axes (a column each, named
/// as the parameter), converged, the summary's fields (kSummaryFields), error (quoted); 10
/// significant digits. Skipped points are left out. Errors are `out`'s state.
void write_sweep_csv(const std::vector<GridAxis>& axes, const std::vector<SweepResult>& results, std::ostream& out);

/// The result of optimize_gait() (api.md "bopbop optimize"): criterion, unit, speed, vary (the
/// bounds searched), optimum, start and reference ({"gait", "value", "summary"}), improvement
/// (1 - optimum / reference), evaluations, infeasible, step, stop and path.
nlohmann::json optimization_json(const OptimizeResult& result);

}  // namespace bopbop::study
