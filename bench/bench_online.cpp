// Online simulation and Director benchmarks (targets and numbers in docs/performance.md,
// "Online simulation and Director"):
//   build/online/bench/bench_online --benchmark_min_time=1 --benchmark_repetitions=3
#include "engine/director.hpp"
#include "engine/motion_coordinator.hpp"
#include "reference_robot.hpp"

#include <benchmark/benchmark.h>

using namespace bopbop;

namespace {

using test_support::robot;

// The reference gait, sampled at the 1 kHz motion rate.
const std::shared_ptr<const Solution>& gait() { return test_support::reference_gait(); }

// One evaluation of H q̈ = P - h with the foot held: frames, composite H and h, Cholesky, solve.
void BM_ForwardDynamics(benchmark::State& state) {
  const SupportTree& tree = robot().model.support_tree(Side::right);
  const Samples& x = gait()->samples;
  VecN q = VecN::Zero(), qd = VecN::Zero(), qdd;
  for (int j = 0; j < kActuated; ++j) {
    q[tree.dof_of[j]] = x.q[100][j];
    qd[tree.dof_of[j]] = x.qd[100][j];
  }
  const VecA P = to_vec(x.torque[100]);
  ForwardDynamicsData d;
  for (auto _ : state) {
    benchmark::DoNotOptimize(forward_dynamics(tree, q, qd, P, ExternalForce{}, qdd, d));
    benchmark::DoNotOptimize(qdd.data());
  }
}
BENCHMARK(BM_ForwardDynamics);

// One 1 kHz motion cycle with tracking feedback (RK4: four evaluations, the sample's one doubling
// as the next cycle's first stage). The counter is simulated seconds per second of CPU: the
// real-time factor on one core (target >= 200).
void BM_MotionCycle(benchmark::State& state) {
  const FlatGround ground;
  MotionCoordinator m(robot().model, ground, gait());
  for (auto _ : state) {
    m.cycle();
    if (m.fallen()) state.SkipWithError("the walk fell");
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()) / 1000.0, benchmark::Counter::kIsRate);
  state.SetLabel("1 kHz, feedback on, walking on over the steps");
}
BENCHMARK(BM_MotionCycle);

// A whole Director tick at the default rates (60 / 1000 / 100 Hz): the mailbox, ~16.7 motion
// cycles, ~1.7 world cycles, the frame.
void BM_DirectorTick(benchmark::State& state) {
  Director d(robot(), gait());
  for (auto _ : state) benchmark::DoNotOptimize(d.tick().index);
  const ProducerStats s = d.stats();
  state.counters["drawer_us_per_frame"] = 1e6 * s.drawer.cpu_seconds / static_cast<double>(s.drawer.cycles);
  state.counters["motion_us_per_cycle"] = 1e6 * s.motion.cpu_seconds / static_cast<double>(s.motion.cycles);
  state.counters["world_us_per_cycle"] = 1e6 * s.world.cpu_seconds / static_cast<double>(s.world.cycles);
  state.SetLabel("display 60, motion 1000, world 100 Hz");
}
BENCHMARK(BM_DirectorTick)->Unit(benchmark::kMicrosecond);

// The same tick with the built-in feedback reading noisy sensors (Command::set_noise): each motion
// cycle also reads the seeded encoders and sole pressure, and the first stage is evaluated again
// with what they read (the sample before was evaluated with the readings before).
void BM_DirectorTickNoisySensors(benchmark::State& state) {
  Director d(robot(), gait());
  SensorNoise noise;
  noise.encoder_angle = 1e-4;  // rad: small enough to walk on for as long as the benchmark runs
  noise.encoder_rate = 1e-3;   // rad/s
  noise.cop = 5e-4;            // m
  d.post(set_noise_command(&noise));
  for (auto _ : state) benchmark::DoNotOptimize(d.tick().index);
  if (d.status().tipping) state.SkipWithError("the walk fell");
  const ProducerStats s = d.stats();
  state.counters["motion_us_per_cycle"] = 1e6 * s.motion.cpu_seconds / static_cast<double>(s.motion.cycles);
  state.SetLabel("display 60, motion 1000, world 100 Hz, noisy sensors");
}
BENCHMARK(BM_DirectorTickNoisySensors)->Unit(benchmark::kMicrosecond);

// A tick that builds a frame and runs no module (paused): the mailbox, the Drawer's frame (world
// pose of every link, ZMP, CoM, pen, powers), the Producer's clocks and the published status.
// Target <= 20 us.
void BM_DirectorTickFrameOnly(benchmark::State& state) {
  Director d(robot(), gait());
  for (int k = 0; k < 30; ++k) d.tick();
  Command pause;
  pause.kind = Command::pause;
  d.post(pause);
  for (auto _ : state) benchmark::DoNotOptimize(d.tick().index);
}
BENCHMARK(BM_DirectorTickFrameOnly)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
