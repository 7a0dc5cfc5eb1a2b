#include "sweep_runner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

namespace bopbop::study {

std::vector<GaitParameters> sweep_grid(const GaitParameters& base, const std::string& parameter,
                                       const std::vector<double>& values) {
  std::vector<GaitParameters> grid;
  for (double v : values) {
    GaitParameters g = base;
    (parameter == "step_period" ? g.step_period : g.step_length) = v;
    grid.push_back(g);
  }
  return grid;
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

namespace {

// One contiguous run of the grid, each point warm-started from the last solved one.
void solve_run(const Robot& robot, const std::vector<GaitParameters>& grid, std::size_t begin, std::size_t end,
               const SweepOptions& options, std::vector<SweepResult>& results, std::atomic<int>& done) {
  std::optional<Solution> neighbour;
  for (std::size_t i = begin; i < end; ++i) {
    if (options.cancel && options.cancel->load()) return;
    SweepResult& r = results[i];
    r.gait = grid[i];
    SolveOptions solve;
    solve.rate = options.rate;
    try {
      try {
        solve.warm_start = neighbour ? &*neighbour : nullptr;
        neighbour = solve_gait(robot.model, robot.human, grid[i], solve);
      } catch (const InfeasibleGait&) {
        if (!solve.warm_start) throw;
        solve.warm_start = nullptr;  // the neighbour was too far: start cold
        neighbour = solve_gait(robot.model, robot.human, grid[i], solve);
      }
      r.solution = *neighbour;
      if (!options.keep_samples) r.solution->samples = Samples{};
    } catch (const ParameterError& e) {
      r.error_code = "invalid_parameter";
      r.error_message = e.what();
      neighbour.reset();
    } catch (const InfeasibleGait& e) {
      r.error_code = "infeasible";
      r.error_message = e.what();
      neighbour.reset();
    }
    const int n = ++done;
    if (options.progress) options.progress(n, static_cast<int>(grid.size()));
  }
}

}  // namespace

std::vector<SweepResult> run_sweep(const Robot& robot, const std::vector<GaitParameters>& grid,
                                   const SweepOptions& options) {
  std::vector<SweepResult> results(grid.size());
  const std::size_t threads = std::max<std::size_t>(
      1, std::min<std::size_t>(grid.size(), options.threads > 0 ? static_cast<std::size_t>(options.threads)
                                                                : std::thread::hardware_concurrency()));
  std::atomic<int> done{0};
  std::vector<std::thread> workers;
  for (std::size_t w = 0; w < threads; ++w) {
    const std::size_t begin = grid.size() * w / threads, end = grid.size() * (w + 1) / threads;
    workers.emplace_back(solve_run, std::cref(robot), std::cref(grid), begin, end, std::cref(options),
                         std::ref(results), std::ref(done));
  }
  for (std::thread& t : workers) t.join();
  return results;
}

}  // namespace bopbop::study
