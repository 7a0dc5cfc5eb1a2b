// Recording benchmarks (numbers in docs/performance.md, "Recordings"):
//   build/release/bench/bench_record --benchmark_min_time=1 --benchmark_repetitions=3
//   --benchmark_report_aggregates_only=true
// What recording costs the Director's loop (the frame kept in the ring, on its thread), against a
// whole tick; and writing 60 s of frames as MCAP (and CSV), which runs on a worker.
#include "api/recording_files.hpp"
#include "api/walk_recorder.hpp"
#include "engine/director.hpp"
#include "reference_robot.hpp"

#include <benchmark/benchmark.h>

#include <fstream>
#include <iterator>
#include <sstream>

using namespace bopbop;

namespace {

using test_support::robot;

// The reference gait, sampled at the 1 kHz motion rate.
const std::shared_ptr<const Solution>& gait() { return test_support::reference_gait(); }

const std::string& urdf() {
  static const std::string text = [] {
    std::ifstream in(std::string(BOPBOP_MODELS_DIR) + "/bopbop.urdf");
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }();
  return text;
}

constexpr double kDisplay = 60.0;  // Hz, the default display rate

// `seconds` of the live walk's frames at 60 Hz, as the ring holds them.
api::Recording walk_for(double seconds) {
  Director d(robot(), gait());
  api::Recording frames;
  for (long k = 0; k < static_cast<long>(seconds * kDisplay); ++k) frames.push_back({d.tick(), gait(), ""});
  return frames;
}

const std::function<std::string()> kNoReason = [] { return std::string(); };

// A Director tick as the server runs it when recording: the tick, then the frame kept in the ring.
void BM_DirectorTickRecorded(benchmark::State& state) {
  Director d(robot(), gait());
  api::WalkRecorder recorder(kDisplay, robot().model.links.size());
  for (auto _ : state) recorder.record(d.tick(), gait(), kNoReason);
  state.SetLabel("display 60, motion 1000, world 100 Hz, the ring filled (7200 frames)");
}
BENCHMARK(BM_DirectorTickRecorded)->Unit(benchmark::kMicrosecond);

// The same tick without the recorder, in the same program: the baseline of the ratio.
void BM_DirectorTick(benchmark::State& state) {
  Director d(robot(), gait());
  for (auto _ : state) benchmark::DoNotOptimize(d.tick().index);
}
BENCHMARK(BM_DirectorTick)->Unit(benchmark::kMicrosecond);

// The recorder's part alone: one frame kept in a full ring (the slot's vectors reused).
void BM_RecordFrame(benchmark::State& state) {
  const api::Recording frames = walk_for(2.0);
  api::WalkRecorder recorder(kDisplay, robot().model.links.size());
  for (std::size_t k = 0; k < recorder.capacity(); ++k)
    recorder.record(frames[k % frames.size()].frame, gait(), kNoReason);
  std::size_t k = 0;
  for (auto _ : state) recorder.record(frames[k++ % frames.size()].frame, gait(), kNoReason);
}
BENCHMARK(BM_RecordFrame)->Unit(benchmark::kMicrosecond);

// 60 s of frames (3600) written as an MCAP file, as `bopbop walk --record` writes it (to
// /dev/null here: the disk is not measured): every channel's JSON message, chunks, indexes and
// summary. Target < 50 ms.
void BM_WriteMcap60s(benchmark::State& state) {
  const api::Recording frames = walk_for(60.0);
  for (auto _ : state) {
    std::ofstream out("/dev/null", std::ios::binary);
    api::McapRecordingWriter writer(robot().model, urdf(), kDisplay, out);
    for (const api::RecordedFrame& frame : frames) writer.add(frame);
    writer.finish();
  }
  state.counters["MB"] =
      static_cast<double>(api::write_recording(frames, robot().model, urdf(), kDisplay).mcap.size()) / 1e6;
}
BENCHMARK(BM_WriteMcap60s)->Unit(benchmark::kMillisecond);

// The part of it that is the Foxglove channels' JSON (foxglove_messages.hpp), the same builders
// as the live endpoint's, without the MCAP records around them.
void BM_FoxgloveMessages60s(benchmark::State& state) {
  const api::Recording frames = walk_for(60.0);
  for (auto _ : state) {
    api::FoxgloveWriter writer(robot().model);
    for (const api::RecordedFrame& f : frames) {
      benchmark::DoNotOptimize(writer.ground_marks(f.frame).size());
      benchmark::DoNotOptimize(writer.transforms(f.frame).size());
      benchmark::DoNotOptimize(writer.joint_states(f.frame).size());
      benchmark::DoNotOptimize(writer.power(f.frame).size());
    }
  }
}
BENCHMARK(BM_FoxgloveMessages60s)->Unit(benchmark::kMillisecond);

// What POST /api/recordings makes of 60 s: the MCAP and the CSV, in memory (then written to disk).
void BM_WriteRecording60s(benchmark::State& state) {
  const api::Recording frames = walk_for(60.0);
  for (auto _ : state) benchmark::DoNotOptimize(api::write_recording(frames, robot().model, urdf(), kDisplay));
}
BENCHMARK(BM_WriteRecording60s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
