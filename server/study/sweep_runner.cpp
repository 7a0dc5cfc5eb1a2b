#include "sweep_runner.hpp"

#include <algorithm>
#include <thread>

namespace bopbop::study {

namespace {

// One point: its solution, or the engine's refusal as an error result.
void solve_point(const Robot& robot, const SweepOptions& options, std::optional<Solution>& neighbour, SweepResult& r) {
  try {
    neighbour = solve_near(robot, r.gait, options.rate, neighbour ? &*neighbour : nullptr);
    r.solution = *neighbour;
    if (!options.keep_samples) r.solution->samples = Samples{};
  } catch (const ParameterError& e) {
    r.error_code = "invalid_parameter";
    r.error_message = e.what();
    r.error_field = e.field();
    neighbour.reset();
  } catch (const InfeasibleGait& e) {
    r.error_code = "infeasible";
    r.error_message = e.what();
    neighbour.reset();
  }
}

}  // namespace

Solution solve_near(const Robot& robot, const GaitParameters& gait, double rate, const Solution* neighbour) {
  SolveOptions solve;
  solve.rate = rate;
  solve.warm_start = neighbour;
  try {
    return solve_gait(robot.model, robot.human, gait, solve);
  } catch (const InfeasibleGait&) {
    if (!neighbour) throw;
    solve.warm_start = nullptr;  // the neighbour was too far: start cold
    return solve_gait(robot.model, robot.human, gait, solve);
  }
}

void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& body) {
  const std::size_t wanted = threads > 0 ? static_cast<std::size_t>(threads) : std::thread::hardware_concurrency();
  const std::size_t n = std::max<std::size_t>(1, std::min(count, wanted));
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i = next++; i < count; i = next++) body(i);
  };
  std::vector<std::thread> workers;
  for (std::size_t w = 1; w < n; ++w) workers.emplace_back(work);
  work();  // this thread is the n-th
  for (std::thread& t : workers) t.join();
}

std::vector<SweepResult> run_sweep(const Robot& robot, const std::vector<GaitParameters>& gaits,
                                   const SweepOptions& options) {
  std::vector<SweepResult> results(gaits.size());
  for (std::size_t i = 0; i < gaits.size(); ++i) results[i].gait = gaits[i];
  std::atomic<int> done{0};
  const std::size_t chains = (gaits.size() + kWarmChain - 1) / kWarmChain;
  parallel_for(chains, options.threads, [&](std::size_t chain) {
    std::optional<Solution> neighbour;  // the chain's last solution
    const std::size_t end = std::min(gaits.size(), (chain + 1) * kWarmChain);
    for (std::size_t i = chain * kWarmChain; i < end; ++i) {
      if (options.cancel && options.cancel->load()) return;
      solve_point(robot, options, neighbour, results[i]);
      const int n = ++done;
      if (options.progress) options.progress(n, static_cast<int>(gaits.size()));
    }
  });
  return results;
}

}  // namespace bopbop::study
