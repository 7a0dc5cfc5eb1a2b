#pragma once
// Solves a list of gaits (a grid, in its order) on several threads. The list is cut into warm-start
// chains of kWarmChain consecutive gaits: the first of a chain is solved cold, each next one from
// its neighbour's solution (cold again when that fails), so a sweep costs little more than its
// cold starts. The chains are fixed by the list alone, so the results do not depend on how many
// threads, processes or machines share the work: any split of the list at multiples of kWarmChain
// solves the same chains (bopbop.distributed relies on it). Used by `bopbop sweep`, `bopbop
// figures`, the REST sweep jobs and the Python package.
#include "gait_grid.hpp"

#include "engine/offline_stage.hpp"

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace bopbop::study {

/// Consecutive gaits of a list solved as one warm-start chain.
constexpr std::size_t kWarmChain = 16;

struct SweepResult {
  GaitParameters gait;
  std::optional<Solution> solution;  // samples kept only with SweepOptions::keep_samples
  std::string error_code;            // "invalid_parameter" or "infeasible" when no solution
  std::string error_message;
  std::string error_field;  // the refused field of an "invalid_parameter" point
  /// A point a cancel stopped before it was solved: neither a solution nor an error.
  bool skipped() const { return !solution && error_code.empty(); }
};

struct SweepOptions {
  int threads = 0;      // 0: every core
  double rate = 250.0;  // Hz, samples of each solution
  bool keep_samples = false;
  std::function<void(int done, int total)> progress;  // called from the workers, any thread
  const std::atomic<bool>* cancel = nullptr;          // stops between points when set
};

/// Solves every gait of `gaits` (results in the same order); a gait that fails is an error
/// result and does not stop the others. Throws nothing of the engine's: each refusal is a result.
std::vector<SweepResult> run_sweep(const Robot& robot, const std::vector<GaitParameters>& gaits,
                                   const SweepOptions& options);

/// solve_gait() warm-started from `neighbour` (may be null), then cold if that finds no periodic
/// gait: a neighbour too far away must not refuse a gait that a cold start solves.
/// @throws as solve_gait().
Solution solve_near(const Robot& robot, const GaitParameters& gait, double rate, const Solution* neighbour);

/// Calls body(i) for i = 0 to count - 1 on `threads` threads (0: every core; never more than
/// count), each taking the next i when it is free. What a body throws ends the program: bodies
/// catch their own errors.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& body);

}  // namespace bopbop::study
