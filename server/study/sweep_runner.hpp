#pragma once
// Solves a grid of gaits on several threads. Each thread takes a contiguous run of the grid and
// warm-starts every gait from its neighbour's solution (cold again when that fails), so a sweep
// costs little more than its cold starts. Used by `bopbop sweep`, `bopbop figures` and the
// REST sweep jobs.
#include "engine/offline_stage.hpp"

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace bopbop::study {

struct SweepResult {
  GaitParameters gait;
  std::optional<Solution> solution;  // samples kept only with SweepOptions::keep_samples
  std::string error_code;            // "invalid_parameter" or "infeasible" when no solution
  std::string error_message;
};

struct SweepOptions {
  int threads = 0;      // 0: every core
  double rate = 250.0;  // Hz, samples of each solution
  bool keep_samples = false;
  std::function<void(int done, int total)> progress;  // called from the workers, any thread
  const std::atomic<bool>* cancel = nullptr;          // stops between points when set
};

/// The grid of a sweep: `values` of one parameter ("step_period" or "step_length") over a base gait.
std::vector<GaitParameters> sweep_grid(const GaitParameters& base, const std::string& parameter,
                                       const std::vector<double>& values);
/// A:B:STEP inclusive of B (within a thousandth of STEP); throws ParameterError naming `field`.
std::vector<double> range_values(const std::string& field, double from, double to, double step, std::size_t max_points);

std::vector<SweepResult> run_sweep(const Robot& robot, const std::vector<GaitParameters>& grid,
                                   const SweepOptions& options);

}  // namespace bopbop::study
