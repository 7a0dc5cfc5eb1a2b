#include "workers.hpp"

#include <chrono>

namespace bopbop::api {

Solution Workers::timed_solve(const Robot& robot, const GaitParameters& gait, const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Solution solution = solve_gait(robot.model, robot.human, gait, options);
  ++solves_;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double total = solve_seconds_.load();
  while (!solve_seconds_.compare_exchange_weak(total, total + seconds)) {
  }
  return solution;
}

Solution Workers::solve_warm(const Robot& robot, const GaitParameters& gait, const Solution& neighbour,
                             SolveOptions options) {
  options.warm_start = &neighbour;
  try {
    return timed_solve(robot, gait, options);
  } catch (const InfeasibleGait&) {
    options.warm_start = nullptr;
    return timed_solve(robot, gait, options);
  }
}

double Workers::mean_solve_time() const {
  const long n = solves_.load();
  return n ? solve_seconds_.load() / static_cast<double>(n) : 0.0;
}

}  // namespace bopbop::api
