// The Director (engine/director.hpp): watches and rates, the mailbox and its urgent commands,
// frames, determinism, pacing and the Producer's figures.
#include "engine/director.hpp"
#include "engine/motion_coordinator.hpp"
#include "malloc_counter.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

using namespace bopbop;

namespace {

using test_support::robot;

// The Director's default rates (DirectorRates) drive every test below that does not set its own:
// 60 Hz frames, 1 kHz motion cycles, 100 Hz world cycles; the reference gait steps every 0.75 s.
constexpr int kTicksPerSecond = 60;        // display ticks per simulated second, at the default 60 Hz
constexpr double kFirstFrameTime = 0.017;  // s: ceil(1000 / 60) / 1000, motion cycles per display tick at 60 / 1000 Hz
// m: no link may move more in one frame; walking, the fastest (the swing foot) moves about 17 mm
// per frame, so a link jumping at a step boundary or a gait change would exceed it.
constexpr double kLargestMovePerFrame = 0.05;
// Forward pushes on the trunk, against docs/online.md "Pushes and tipping": a push of 20 N for
// 0.1 s at mid-step is recovered, one of 40 N tips the robot over.
constexpr double kRecoveredPush = 10.0;  // N, for 0.1 s: half the 20 N that is recovered
constexpr double kTippingPush = 80.0;    // N, for 0.3 s: twice the 40 N that tips, for three times as long

std::shared_ptr<const Solution> solved(const GaitParameters& gait = {}) {
  SolveOptions options;
  options.rate = DirectorRates{}.motion;  // samples at the motion rate, as `bopbop walk` solves
  return std::make_shared<const Solution>(solve_gait(robot().model, robot().human, gait, options));
}
const std::shared_ptr<const Solution>& reference_gait() {
  static const auto g = solved();
  return g;
}

Command make(Command::Kind kind) {
  Command c;
  c.kind = kind;
  return c;
}
Command speed(double factor) {
  Command c = make(Command::speed);
  c.speed_factor = factor;
  return c;
}
Command push(double fx, double fy, double duration) {
  Command c = make(Command::push);
  c.force = {fx, fy, 0.0};
  c.duration = duration;
  return c;
}

bool same_frame(const Frame& a, const Frame& b) {
  if (a.index != b.index || a.time != b.time || a.step != b.step || a.support != b.support || a.q != b.q ||
      a.zmp != b.zmp || a.com != b.com || a.pen != b.pen || a.power != b.power || a.joint_power != b.joint_power ||
      a.tipping != b.tipping || a.speed != b.speed || a.paused != b.paused || a.links.size() != b.links.size())
    return false;
  for (std::size_t l = 0; l < a.links.size(); ++l)
    if (a.links[l].position != b.links[l].position || a.links[l].orientation != b.links[l].orientation) return false;
  return true;
}

// Largest change of any link's position between two frames (m).
double moved(const Frame& a, const Frame& b) {
  double d = 0.0;
  for (std::size_t l = 0; l < a.links.size(); ++l)
    for (int i = 0; i < 3; ++i) d = std::max(d, std::abs(a.links[l].position[i] - b.links[l].position[i]));
  return d;
}

int link_index(const std::string& name) {
  for (std::size_t l = 0; l < robot().model.links.size(); ++l)
    if (robot().model.links[l].name == name) return static_cast<int>(l);
  return -1;
}

}  // namespace

// ---- watches and rates --------------------------------------------------------------------------

TEST(Director, EachSimulatedSecondHoldsExactlyRateCyclesOfEveryModule) {
  const std::vector<DirectorRates> sets = {{60, 1000, 100},  {50, 400, 30}, {30, 240, 90},
                                           {24, 1000, 1000}, {60, 600, 60}, {144, 1000, 7}};
  for (const DirectorRates& r : sets) {
    Director d(robot(), reference_gait(), r);
    for (int second = 1; second <= 3; ++second) {
      for (int k = 0; k < static_cast<int>(r.display); ++k) {
        d.tick();
        // After every tick the watches are synchronised: each at or past the Drawer's, by less than a cycle.
        const ProducerStats s = d.stats();
        ASSERT_GE(s.motion.watch, s.drawer.watch - 1e-12);
        ASSERT_LT(s.motion.watch, s.drawer.watch + 1.0 / r.motion - 1e-12);
        ASSERT_GE(s.world.watch, s.drawer.watch - 1e-12);
        ASSERT_LT(s.world.watch, s.drawer.watch + 1.0 / r.world - 1e-12);
      }
      const ProducerStats s = d.stats();
      EXPECT_EQ(s.drawer.cycles, second * static_cast<long>(r.display)) << r.display;
      EXPECT_EQ(s.motion.cycles, second * static_cast<long>(r.motion)) << r.motion;
      EXPECT_EQ(s.world.cycles, second * static_cast<long>(r.world)) << r.world;
      EXPECT_EQ(s.ticks, second * static_cast<long>(r.display));
      EXPECT_DOUBLE_EQ(s.drawer.watch, second);
      EXPECT_DOUBLE_EQ(d.status().time, second);  // the motion's own clock agrees
    }
  }
}

TEST(Director, RefusesRatesOutOfRangeNamingTheModule) {
  try {
    Director d(robot(), reference_gait(), {60, 50, 100});
    FAIL() << "a 50 Hz motion rate was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "motion");
  }
  EXPECT_THROW(Director(robot(), reference_gait(), {0, 1000, 100}), ParameterError);
  EXPECT_THROW(Director(robot(), reference_gait(), {60, 1000, -1}), ParameterError);
  EXPECT_THROW(Director(robot(), nullptr), ParameterError);
}

TEST(Director, ATickAllocatesNothing) {
  if (!test::kCanCountMallocs) GTEST_SKIP() << "no malloc counting under this allocator";
  Director d(robot(), reference_gait());
  for (int k = 0; k < 5; ++k) d.tick();  // past the first tick's one-off work
  const long before = test::malloc_count();
  for (int k = 0; k < 5 * kTicksPerSecond; ++k) d.tick();  // five seconds: six step boundaries of 0.75 s
  EXPECT_EQ(test::malloc_count(), before);
}

// ---- frames -------------------------------------------------------------------------------------

TEST(Director, FramesHoldEverythingAViewerDraws) {
  Director d(robot(), reference_gait());
  const Model& model = robot().model;
  const Frame& first = d.tick();
  EXPECT_EQ(first.index, 0);
  EXPECT_NEAR(first.time, kFirstFrameTime, 1e-12);  // the first motion cycle at or past 1/60 s
  EXPECT_EQ(first.step, 0);
  EXPECT_EQ(first.support, Side::right);
  ASSERT_EQ(first.links.size(), model.links.size());
  // The right sole centre at the origin, in the frame's own link pose.
  const LinkPose& foot = first.links[model.foot[0]];
  const Eigen::Quaterniond qf(foot.orientation[0], foot.orientation[1], foot.orientation[2], foot.orientation[3]);
  const Vec3 sole = Vec3(foot.position[0], foot.position[1], foot.position[2]) + qf * model.sole.centre;
  EXPECT_LT(sole.norm(), 1e-12);
  Frame previous = first;
  double largest_move = 0.0;
  constexpr int kFrames = 200;  // after the first; 201 frames end at ceil(201 * 1000 / 60) ms = 3.35 s
  for (int k = 0; k < kFrames; ++k) {
    const Frame& f = d.tick();
    EXPECT_EQ(f.index, previous.index + 1);
    EXPECT_GT(f.time, previous.time);
    for (const LinkPose& p : f.links) {
      const double n = std::sqrt(p.orientation[0] * p.orientation[0] + p.orientation[1] * p.orientation[1] +
                                 p.orientation[2] * p.orientation[2] + p.orientation[3] * p.orientation[3]);
      EXPECT_NEAR(n, 1.0, 1e-12);
    }
    const LinkPose& pen = f.links[link_index("pen")];
    EXPECT_EQ(f.pen, pen.position);
    EXPECT_NEAR(f.zmp[2], 0.0, 1e-9);  // on the support sole, on the ground
    EXPECT_GT(f.pen[2], f.com[2]);     // the pen is at the top of the trunk
    double sum = 0.0;
    for (int j = 0; j < kActuated; ++j) sum += std::abs(f.joint_power[j]);
    EXPECT_DOUBLE_EQ(f.power, sum);
    EXPECT_FALSE(f.tipping);
    largest_move = std::max(largest_move, moved(previous, f));
    previous = f;
  }
  EXPECT_GE(previous.step, 4);                    // 3.35 s are four boundaries of 0.75 s steps crossed
  EXPECT_LT(largest_move, kLargestMovePerFrame);  // no jump at any of them
  // It walked forward: from x = -L / 2 = -0.10 m at L / T = 0.27 m/s for 3.35 s, to about 0.81 m.
  EXPECT_GT(previous.links[model.pelvis].position[0], 0.6);
}

TEST(Director, TheSameCommandsGiveTheSameFrames) {
  GaitParameters shorter;
  shorter.step_length = 0.18;
  const auto other = solved(shorter);
  Director a(robot(), reference_gait()), b(robot(), reference_gait());
  // A script of every kind of command at ticks of its own (any ticks would do), over 400 ticks
  // (6.7 s at 60 Hz); the push is one the walk recovers from, so that the commands after it act on
  // a walk.
  for (int k = 0; k < 400; ++k) {
    for (Director* d : {&a, &b}) {
      if (k == 20) d->post(push(8.0, 0.0, 0.1));  // N, below kRecoveredPush
      if (k == 60) d->post(speed(2.0));
      if (k == 90) {
        Command c = make(Command::set_gait);
        c.plan = {other};
        d->post(c);
      }
      if (k == 250) d->post(make(Command::pause));
      if (k == 260) d->post(make(Command::resume));
      if (k == 300) d->post(make(Command::reset));
    }
    ASSERT_TRUE(same_frame(a.tick(), b.tick())) << "tick " << k;
  }
}

// ---- mailbox ------------------------------------------------------------------------------------

TEST(Director, UrgentCommandsOvertakeNormalOnes) {
  Director d(robot(), reference_gait());
  d.post(speed(2.0));
  d.post(speed(3.0));
  d.post(push(5.0, 0.0, 0.05));
  d.post(make(Command::pause));  // posted last, executed first
  const Frame& f1 = d.tick();
  EXPECT_TRUE(f1.paused);
  EXPECT_EQ(f1.time, 0.0);   // paused before the first motion cycle
  EXPECT_EQ(f1.speed, 2.0);  // and one normal command per tick
  EXPECT_EQ(d.tick().speed, 3.0);
  EXPECT_EQ(d.stats().commands, 3);
  d.post(make(Command::resume));  // normal: waits behind the push
  EXPECT_TRUE(d.tick().paused);
  EXPECT_FALSE(d.tick().paused);
  // A reset overtakes the normal commands waiting before it too.
  for (int k = 0; k < 30; ++k) d.tick();
  d.post(speed(0.5));
  d.post(make(Command::reset));
  const Frame& f = d.tick();
  EXPECT_EQ(f.index, 0);  // back to the start...
  EXPECT_NEAR(f.time, kFirstFrameTime, 1e-12);
  EXPECT_EQ(f.speed, 0.5);  // ...and then the speed
}

TEST(Director, PauseHoldsTheWatchesWhileFramesGoOn) {
  Director d(robot(), reference_gait());
  for (int k = 0; k < 10; ++k) d.tick();
  const double t = d.status().time;
  d.post(make(Command::pause));
  for (int k = 0; k < 10; ++k) {
    const Frame& f = d.tick();
    EXPECT_TRUE(f.paused);
    EXPECT_EQ(f.time, t);
  }
  const DirectorRates rates;  // the ten ticks before the pause, at the default rates
  EXPECT_EQ(d.stats().motion.cycles, static_cast<long>(std::ceil(10 * rates.motion / rates.display)));
  d.post(make(Command::resume));
  EXPECT_GT(d.tick().time, t);
}

TEST(Director, PostChecksRangesBeforeAnythingIsPosted) {
  Director d(robot(), reference_gait());
  const auto field_of = [&](const Command& c) {
    try {
      d.post(c);
    } catch (const ParameterError& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  // Just outside and at the ends of the accepted ranges: a speed factor of 0.1 to 4 (kSpeedFactor),
  // a push of at most 1000 N (kMaxPushForce) for more than 0 and at most 5 s (kMaxPushDuration).
  EXPECT_EQ(field_of(speed(0.05)), "speed");
  EXPECT_EQ(field_of(speed(4.5)), "speed");
  EXPECT_EQ(field_of(speed(std::nan(""))), "speed");
  EXPECT_EQ(field_of(push(2000.0, 0.0, 0.1)), "force");
  EXPECT_EQ(field_of(push(10.0, 0.0, 0.0)), "duration");
  EXPECT_EQ(field_of(push(10.0, 0.0, 6.0)), "duration");
  EXPECT_EQ(field_of(make(Command::set_gait)), "gait");
  EXPECT_EQ(field_of(speed(0.1)), "accepted");
  EXPECT_EQ(field_of(speed(4.0)), "accepted");
  d.tick();
  EXPECT_EQ(d.stats().commands, 1);  // only the accepted ones were posted (one per tick)
}

TEST(Director, AFullMailboxRefusesMore) {
  Director d(robot(), reference_gait());
  for (std::size_t k = 0; k < kMailboxCapacity; ++k) d.post(speed(1.0));
  EXPECT_THROW(d.post(make(Command::pause)), MailboxFull);
}

// ---- gaits, pushes, tipping ---------------------------------------------------------------------

TEST(Director, ANewGaitIsAnnouncedPendingAndTakenAtTheNextBoundary) {
  GaitParameters slower;
  slower.step_period = 0.8;
  const auto next = solved(slower);
  Director d(robot(), reference_gait());
  for (int k = 0; k < 10; ++k) d.tick();
  Command c = make(Command::set_gait);
  c.plan = {next};
  d.post(c);
  Frame previous = d.tick();
  EXPECT_EQ(d.status().next, next);
  EXPECT_EQ(d.status().gait, reference_gait());
  EXPECT_EQ(d.stats().solves, 1);
  EXPECT_EQ(d.stats().last_solve_time, next->summary.solve_time);
  double largest_move = 0.0;
  while (previous.step < 3 && !previous.tipping) {
    const Frame& f = d.tick();
    largest_move = std::max(largest_move, moved(previous, f));
    if (f.step == 1) {
      EXPECT_EQ(d.status().gait, next);
      EXPECT_EQ(d.status().next, nullptr);
    }
    previous = f;
  }
  EXPECT_LT(largest_move, kLargestMovePerFrame);
  EXPECT_FALSE(previous.tipping);
}

TEST(Director, APushThatTipsIsReportedAndTheWalkStops) {
  Director d(robot(), reference_gait());
  for (int k = 0; k < kTicksPerSecond; ++k) d.tick();  // one second: a third into the second step
  d.post(push(kTippingPush, 0.0, 0.3));
  Frame f = d.tick();
  for (int k = 0; k < kTicksPerSecond / 2 && !f.tipping; ++k) f = d.tick();  // within half a second
  ASSERT_TRUE(f.tipping);
  const SimStatus s = d.status();
  EXPECT_TRUE(s.tipping);
  EXPECT_NE(s.tipping_reason.find("ZMP"), std::string::npos) << s.tipping_reason;
  const Frame later = d.tick();
  EXPECT_EQ(later.q, f.q);
  EXPECT_GT(later.time, f.time);
  d.post(make(Command::reset));
  EXPECT_FALSE(d.tick().tipping);
  EXPECT_TRUE(d.status().tipping_reason.empty());
}

TEST(Director, ASmallPushIsRecovered) {
  Director d(robot(), reference_gait());
  for (int k = 0; k < kTicksPerSecond; ++k) d.tick();  // one second: a third into the second step
  d.post(push(kRecoveredPush, 0.0, 0.1));
  Frame f = d.tick();
  while (f.step < 6 && !f.tipping) f = d.tick();  // four steps after the push's
  EXPECT_FALSE(f.tipping);
}

// ---- pacing and the Producer --------------------------------------------------------------------

TEST(Director, RunPacesTicksByTheWallClockTimesTheSpeed) {
  DirectorRates rates;
  rates.display = 50.0;           // Hz: a tick is 0.02 s of simulated time
  constexpr double kSpeed = 4.0;  // the fastest factor (kSpeedFactor): 0.005 s of wall time per tick
  Director d(robot(), reference_gait(), rates);
  d.post(speed(kSpeed));
  std::atomic<bool> stop{false};
  long frames = 0;
  const auto start = std::chrono::steady_clock::now();
  std::thread loop([&] { d.run(stop, [&](const Frame&) { ++frames; }); });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  stop = true;
  loop.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double expected = wall * rates.display * kSpeed;  // 200 ticks per second of wall time
  EXPECT_GT(frames, 0.6 * expected);
  EXPECT_LT(frames, 1.1 * expected + 2);
  // Simulated time per tick is fixed, 1 / 50 Hz, within one tick.
  EXPECT_NEAR(d.status().time, 0.02 * static_cast<double>(frames), 0.02);
}

TEST(Director, ALateTickIsAnOverrunAndTheScheduleMovesOn) {
  Director d(robot(), reference_gait());                      // 60 Hz: 16.7 ms per tick
  constexpr auto kFrameWork = std::chrono::milliseconds(30);  // longer than a tick: every tick late
  constexpr auto kRunFor = std::chrono::milliseconds(400);
  std::atomic<bool> stop{false};
  long frames = 0;
  std::thread loop([&] {
    d.run(stop, [&](const Frame&) {
      ++frames;
      std::this_thread::sleep_for(kFrameWork);
    });
  });
  std::this_thread::sleep_for(kRunFor);
  stop = true;
  loop.join();
  const ProducerStats s = d.stats();
  EXPECT_GE(s.overruns, frames - 1);
  // kRunFor / kFrameWork = 13.3, and the tick in progress: no catching up with bursts of ticks.
  EXPECT_LE(frames, 15);
  EXPECT_EQ(s.ticks, frames);
}

TEST(Director, TheProducerCountsCpuTimePerModuleAndIsReadableFromAnyThread) {
  Director d(robot(), reference_gait());
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    while (!stop) {
      const ProducerStats s = d.stats();
      const SimStatus st = d.status();
      EXPECT_LE(s.drawer.watch, st.time + 1e-9);
    }
  });
  for (int k = 0; k < 2 * kTicksPerSecond; ++k) d.tick();  // two simulated seconds
  stop = true;
  reader.join();
  const ProducerStats s = d.stats();
  EXPECT_GT(s.motion.cpu_seconds, 0.0);
  EXPECT_GT(s.drawer.cpu_seconds, 0.0);
  EXPECT_GT(s.world.cpu_seconds, 0.0);
  EXPECT_GT(s.motion.cpu_seconds, s.world.cpu_seconds);  // 1000 Hz of dynamics against 100 Hz of ground checks
  EXPECT_EQ(s.drawer.cycles, 120);                       // 2 s at 60 Hz
  EXPECT_EQ(s.motion.cycles, 2000);                      // at 1 kHz
  EXPECT_EQ(s.world.cycles, 200);                        // at 100 Hz
}
