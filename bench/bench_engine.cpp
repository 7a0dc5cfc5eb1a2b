// Engine benchmarks (targets and numbers in docs/performance.md, "Engine"):
//   build/release/bench/bench_engine --benchmark_min_time=0.5
#include "engine/dynamics.hpp"
#include "engine/leg_motion.hpp"
#include "engine/newton_euler.hpp"
#include "engine/offline_stage.hpp"
#include "reference_robot.hpp"
#include "study/gait_optimizer.hpp"
#include "study/sweep_runner.hpp"

#include <benchmark/benchmark.h>

using namespace bopbop;

namespace {

using test_support::robot;

VecN some_state(double scale) {
  VecN v;
  for (int i = 0; i < kDof; ++i) v[i] = scale * std::sin(1.7 * i + 0.3);
  v[floor_roll] = v[floor_pitch] = 0.0;
  return v;
}

// One right-hand side of the semi-inverse system: leg motion, frames, accelerations, equation 10,
// at instants never visited before (each lap of the step starts a little later, so the system
// remembers none of them).
void BM_SemiInverseRhs(benchmark::State& state) {
  const GaitParameters gait;
  const LegMotion legs(robot().model.leg, robot().human, gait.step_length, gait.step_period);
  TrunkSystem system(robot().model.support_tree(Side::right), legs, gait.zmp_schedule);
  Vec2 qx(0.1, -0.05), qxd(0.2, 0.3), qxdd;
  double t = 0.0, lap = 0.0;
  for (auto _ : state) {
    t = t > 0.7 ? (lap += 1.3e-7) : t + 1e-3;
    benchmark::DoNotOptimize(system(t, qx, qxd, qxdd));
    benchmark::DoNotOptimize(qxdd);
  }
}
BENCHMARK(BM_SemiInverseRhs);

// The same right-hand side at the instant of the previous call, for another trunk state: what the
// perturbed copies of a sensitivity bundle cost (only the trunk's bodies are recomputed).
void BM_SemiInverseRhsSameInstant(benchmark::State& state) {
  const GaitParameters gait;
  const LegMotion legs(robot().model.leg, robot().human, gait.step_length, gait.step_period);
  TrunkSystem system(robot().model.support_tree(Side::right), legs, gait.zmp_schedule);
  Vec2 qx(0.1, -0.05), qxd(0.2, 0.3), qxdd;
  const double t = 0.3;
  for (auto _ : state) {
    qx[0] = qx[0] > 0.2 ? 0.1 : qx[0] + 1e-6;
    benchmark::DoNotOptimize(system(t, qx, qxd, qxdd));
    benchmark::DoNotOptimize(qxdd);
  }
}
BENCHMARK(BM_SemiInverseRhsSameInstant);

// The prescribed leg kinematics at one instant: the six leg joints' angles, rates and accelerations
// (inverse kinematics of the hip and swing-sole paths), at times spread over the reference step.
void BM_LegMotionAt(benchmark::State& state) {
  const GaitParameters gait;
  const LegMotion legs(robot().model.leg, robot().human, gait.step_length, gait.step_period);
  LegJoints j;
  double t = 0.0;
  for (auto _ : state) {
    t = t > 0.7 ? 0.0 : t + 1e-3;
    legs.at(t, j);
    benchmark::DoNotOptimize(j.qdd.data());
  }
}
BENCHMARK(BM_LegMotionAt);

// Building the leg motion of a step (fits, hip height, joint-limit check): once per solve.
void BM_LegMotionConstruction(benchmark::State& state) {
  const GaitParameters gait;
  for (auto _ : state) {
    const LegMotion legs(robot().model.leg, robot().human, gait.step_length, gait.step_period);
    benchmark::DoNotOptimize(legs.step_length());
  }
}
BENCHMARK(BM_LegMotionConstruction)->Unit(benchmark::kMicrosecond);

void BM_PaperHandh(benchmark::State& state) {
  const SupportTree& tree = robot().model.support_tree(Side::right);
  PaperDynamics out;
  const VecN q = some_state(0.4), qd = some_state(1.5);
  for (auto _ : state) {
    paper_dynamics(tree, q, qd, out);
    benchmark::DoNotOptimize(out.H.data());
  }
}
BENCHMARK(BM_PaperHandh);

void BM_NewtonEuler(benchmark::State& state) {
  const SupportTree& tree = robot().model.support_tree(Side::right);
  NewtonEulerData d;
  const VecN q = some_state(0.4), qd = some_state(1.5), qdd = some_state(5.0);
  for (auto _ : state) benchmark::DoNotOptimize(inverse_dynamics(tree, q, qd, qdd, d));
}
BENCHMARK(BM_NewtonEuler);

void BM_ColdSolveReferenceGait(benchmark::State& state) {
  const GaitParameters gait;
  long evaluations = 0;
  for (auto _ : state) evaluations = solve_gait(robot().model, robot().human, gait).summary.evaluations;
  state.counters["evaluations"] = static_cast<double>(evaluations);  // right-hand sides per solve
  state.SetLabel("T 0.75 s, L 0.204 m, 250 Hz samples");
}
BENCHMARK(BM_ColdSolveReferenceGait)->Unit(benchmark::kMillisecond);

void BM_WarmSolveNeighbour(benchmark::State& state) {
  GaitParameters gait;
  const Solution neighbour = solve_gait(robot().model, robot().human, gait);
  gait.step_length += 0.005;
  SolveOptions options;
  options.warm_start = &neighbour;
  long evaluations = 0;
  for (auto _ : state) evaluations = solve_gait(robot().model, robot().human, gait, options).summary.evaluations;
  state.counters["evaluations"] = static_cast<double>(evaluations);  // right-hand sides per solve
  state.SetLabel("from L 0.204 m to 0.209 m");
}
BENCHMARK(BM_WarmSolveNeighbour)->Unit(benchmark::kMillisecond);

void BM_Sweep100Gaits(benchmark::State& state) {
  const auto grid =
      study::sweep_grid(GaitParameters{}, "step_length", study::range_values("step_length", 0.10, 0.298, 0.002, 200));
  study::SweepOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(study::run_sweep(robot(), grid, options));
  state.SetLabel(std::to_string(grid.size()) + " step lengths");
}
BENCHMARK(BM_Sweep100Gaits)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// A 2-D grid, 10 periods x 10 lengths: warm starts jump back at every row of lengths.
void BM_SweepGrid10x10(benchmark::State& state) {
  const study::GaitGrid grid{GaitParameters{},
                             {{"step_period", study::range_values("step_period", 0.6, 0.96, 0.04, 10)},
                              {"step_length", study::range_values("step_length", 0.12, 0.30, 0.02, 10)}}};
  const std::vector<GaitParameters> gaits = study::grid_gaits(grid);
  study::SweepOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(study::run_sweep(robot(), gaits, options));
  state.SetLabel(std::to_string(gaits.size()) + " gaits");
}
BENCHMARK(BM_SweepGrid10x10)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The searches of docs/results.md: the cheapest period at L = 0.204 m, and the cheapest x of the
// three ZMP segments at the reference step (energy per metre, 250 Hz samples).
void BM_OptimizeGait(benchmark::State& state) {
  study::OptimizeOptions options;
  const bool zmp = state.range(0) == 3;
  for (const char* p : zmp ? std::vector<const char*>{"zmp_schedule[0].x", "zmp_schedule[1].x", "zmp_schedule[2].x"}
                           : std::vector<const char*>{"step_period"})
    options.vary.push_back(study::full_bound(p, robot().model.sole));
  options.threads = static_cast<int>(state.range(1));
  int evaluations = 0;
  for (auto _ : state) evaluations = study::optimize_gait(robot(), GaitParameters{}, options).evaluations;
  state.SetLabel((zmp ? std::string("3 ZMP points, ") : std::string("step period, ")) + std::to_string(evaluations) +
                 " solves");
}
BENCHMARK(BM_OptimizeGait)
    ->Args({1, 1})
    ->Args({1, 2})
    ->Args({3, 1})
    ->Args({3, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
