#include "director.hpp"

#include "motion_coordinator.hpp"
#include "world.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <iomanip>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

namespace bopbop {

namespace {

// The Producer's clocks. CPU time is the loop thread's (CLOCK_THREAD_CPUTIME_ID), so that the
// modules are charged for their work and not for time the thread spends descheduled; reading it
// is a system call (2 us on a virtual machine), so a tick reads it twice, at its start and end,
// and shares the difference between the modules in proportion to their steady-clock time.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void check_command(const Command& c, double motion_rate) {
  std::ostringstream out;
  switch (c.kind) {
    case Command::speed: check_range("speed", c.speed_factor, kSpeedFactor, ""); return;
    case Command::push: {
      const double f = std::hypot(c.force[0], c.force[1], c.force[2]);
      if (!(f <= kMaxPushForce)) {
        out << "the push force must be at most " << kMaxPushForce << " N, got " << f << " N";
        throw ParameterError("force", out.str());
      }
      if (!(c.duration > 0.0 && c.duration <= kMaxPushDuration)) {
        out << "the push duration must be more than 0 and at most " << kMaxPushDuration << " s, got " << c.duration;
        throw ParameterError("duration", out.str());
      }
      return;
    }
    case Command::set_gait:
    case Command::restart:
      if (c.plan.empty()) throw ParameterError("gait", "no gait given");
      for (const auto& gait : c.plan) {
        const Nominal walkable(gait);  // throws ParameterError("gait") for one that cannot be walked
        (void)walkable;
      }
      return;
    case Command::snapshot:
      if (!c.snapshot_of) throw ParameterError("snapshot", "a snapshot needs a promise to fulfil");
      return;
    case Command::take_control:
      if (c.controller) validate(c.controller_settings, motion_rate);
      return;
    case Command::set_noise:
      if (c.noise) validate(*c.noise);
      return;
    default: return;
  }
}

// The world pose of a link as a frame carries it: position and unit quaternion (w, x, y, z).
LinkPose link_pose_of(const Pose& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Vec3& p = pose.translation();
  return {{p.x(), p.y(), p.z()}, {q.w(), q.x(), q.y(), q.z()}};
}

std::array<double, 3> array_of(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

// The Writer's mailbox (paper 3.1-3.2): commands posted from any thread, filed as urgent or
// normal; the loop takes every urgent one first, then one normal one per tick.
class Mailbox {
 public:
  void post(Command command) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (urgent_.size() + normal_.size() >= kMailboxCapacity)
      throw MailboxFull("the Director's mailbox is full: try again later");
    (command.urgent() ? urgent_ : normal_).push_back(std::move(command));
  }
  // The next command for this tick, if any: urgent ones while there are, then one normal one.
  bool take(Command& out, bool normal_taken) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::deque<Command>& from = !urgent_.empty() ? urgent_ : normal_;
    if (from.empty() || (&from == &normal_ && normal_taken)) return false;
    out = std::move(from.front());
    from.pop_front();
    return true;
  }

 private:
  std::mutex mutex_;
  std::deque<Command> urgent_, normal_;
};

struct Director::Impl {
  Impl(const Robot& r, std::shared_ptr<const Solution> gait, DirectorRates rates_in, Control control,
       const Model* simulated)
      : robot(r), rates(rates_in), modules(r.model, ground, std::move(gait), rates_in, control, simulated) {
    frame.links.resize(robot.model.links.size());
    poses.resize(robot.model.links.size());
    publish();
  }

  MotionCoordinator& motion() { return modules.motion(); }

  void take_mail();
  void execute(const Command& c);
  void take_controller(const Command& c);
  void control_instant();
  void sense_for_feedback();
  void restart_sensors();
  void release_controller(const std::string& reason);
  void take_mismatch(const Command& c);
  void count_solve(const Solution& gait);
  void restart_watches();
  std::array<double, 2> run_modules();
  void draw();
  void publish();

  const Robot& robot;
  const DirectorRates rates;
  const FlatGround ground;
  Modules modules;  // the Motion Coordinator and BopBop World, with their watches
  Mailbox mailbox;

  // The external controller in charge, if any, and the sensors it reads (ControllerPort).
  std::shared_ptr<ControllerPort> controller;
  Sensors sensors;
  long cycles_per_instant = 1;  // motion cycles between two control instants
  bool fall_told = false;       // the controller knows the walk has stopped

  // The mismatched robot simulated (Command::set_mismatch), and the one a fall in progress turns,
  // which must live until the fall is over (the next reset or restart).
  std::shared_ptr<const Model> simulated, toppling;
  std::shared_ptr<const ModelMismatch> mismatch;
  // The built-in feedback's own sensors, when they are noisy (Command::set_noise).
  std::optional<Sensors> feedback_sensors;
  std::shared_ptr<const SensorNoise> noise;
  ControllerStatus controller_status;
  std::shared_ptr<const ControllerSettings> controller_settings;  // the frames' copy, while external

  // The Drawer's watch, the simulated time it shows in display periods since the start or the
  // last reset: each tick adds the speed factor (simulated s = drawer_watch / display).
  double drawer_watch = 0.0;
  std::vector<std::function<void()>> taken;  // this tick's commands' callbacks
  bool paused = false;
  double speed = 1.0;
  Frame frame;
  std::vector<Pose> poses;
  long frames = 0;  // since the start or the last reset
  ProducerStats producer;

  mutable std::mutex shared_mutex;  // guards the two snapshots below
  ProducerStats shared_stats;
  SimStatus shared_status;
};

void Director::Impl::take_mail() {
  Command c;
  bool normal_taken = false;
  while (mailbox.take(c, normal_taken)) {
    normal_taken = normal_taken || !c.urgent();
    execute(c);
  }
}

void Director::Impl::execute(const Command& c) {
  ++producer.commands;
  if (c.taken) taken.push_back(c.taken);
  switch (c.kind) {
    case Command::set_gait:
      motion().set_gait(c.plan);  // taken at the next step boundary
      count_solve(*c.plan.back());
      break;
    case Command::restart:
      motion().restart(c.plan.back());
      count_solve(*c.plan.back());
      restart_watches();
      restart_sensors();
      toppling.reset();
      break;
    case Command::snapshot: c.snapshot_of->set_value(Snapshot{modules, drawer_watch, {simulated, toppling}}); break;
    case Command::pause: paused = true; break;
    case Command::resume: paused = false; break;
    case Command::speed: speed = c.speed_factor; break;
    case Command::push: motion().push(Vec3(c.force[0], c.force[1], c.force[2]), c.duration); break;
    case Command::reset:
      motion().reset();
      restart_watches();
      restart_sensors();
      toppling.reset();
      break;
    case Command::set_mismatch: take_mismatch(c); break;
    case Command::take_control: take_controller(c); break;
    case Command::set_noise:
      noise = c.noise;
      feedback_sensors = noise ? std::optional<Sensors>(Sensors(*noise)) : std::nullopt;
      motion().set_sensor_error({});
      break;
  }
}

void Director::Impl::restart_sensors() {
  sensors.restart();
  if (feedback_sensors) feedback_sensors->restart();
}

// Before a motion cycle: what the built-in feedback's noisy sensors read wrong, held for the cycle.
void Director::Impl::sense_for_feedback() {
  if (!feedback_sensors || motion().fallen()) return;
  motion().set_sensor_error(feedback_sensors->feedback_error(motion()));
}

void Director::Impl::take_controller(const Command& c) {
  if (!c.controller) return release_controller("the built-in control was asked to take charge back");
  if (controller) release_controller("another controller took charge");
  controller = c.controller;
  sensors = Sensors(c.controller_settings.noise);
  cycles_per_instant = std::lround(rates.motion / c.controller_settings.rate);
  controller_status.external = true;
  controller_status.settings = c.controller_settings;
  controller_settings = std::make_shared<const ControllerSettings>(c.controller_settings);
  controller_status.answers = controller_status.misses = 0;
  motion().set_external(ExternalTorque{});
}

void Director::Impl::take_mismatch(const Command& c) {
  if (motion().fallen() && !toppling) toppling = simulated;  // the robot it fell as
  simulated = c.simulated;
  mismatch = c.simulated ? c.mismatch : nullptr;
  motion().simulate(simulated.get());
}

void Director::Impl::release_controller(const std::string& reason) {
  controller.reset();
  motion().set_external(ExternalTorque{});
  controller_status.external = false;
  controller_status.released = reason;
  controller_settings = nullptr;
}

// Before a motion cycle: at a control instant, the readings of the state reached for the
// external controller's answer, which holds until the next instant.
void Director::Impl::control_instant() {
  if (!controller) return;
  if (motion().fallen()) {
    if (!fall_told) controller->fell(motion().reason());
    fall_told = true;
    return;
  }
  fall_told = false;
  if (motion().cycles() % cycles_per_instant != 0) return;
  const ControllerSettings& settings = controller_status.settings;
  const ControllerAnswer answer = controller->exchange(sensors.read(motion()), 1.0 / settings.rate / speed);
  switch (answer.kind) {
    case ControllerAnswer::torques:
      ++controller_status.answers;
      motion().set_external(ExternalTorque{answer.command.added, settings.feedback && answer.command.feedback});
      break;
    case ControllerAnswer::missed:
      ++controller_status.misses;
      if (settings.on_miss == OnMiss::built_in) motion().set_external(ExternalTorque{});
      break;
    case ControllerAnswer::released: release_controller(answer.reason); break;
  }
}

void Director::Impl::count_solve(const Solution& gait) {
  ++producer.solves;
  producer.last_solve_time = gait.summary.solve_time;
  producer.mean_solve_time +=  // running mean
      (producer.last_solve_time - producer.mean_solve_time) / static_cast<double>(producer.solves);
}

void Director::Impl::restart_watches() {
  drawer_watch = 0.0;
  modules.restart_watches();
  frames = 0;
}

// Paper 3.2: the Drawer's watch first, then the Motion Coordinator until its watch is at least
// the Drawer's, then BopBop World likewise (modules.hpp). Returns the steady-clock time of the
// motion's and the world's cycles (s).
std::array<double, 2> Director::Impl::run_modules() {
  const double t0 = wall_seconds();
  if (!paused) drawer_watch += speed;
  producer.motion.cycles += modules.run_motion(drawer_watch, [this] {
    sense_for_feedback();
    control_instant();
  });
  const double t1 = wall_seconds();
  producer.world.cycles += modules.run_world(drawer_watch);
  return {t1 - t0, wall_seconds() - t1};
}

// The Drawer's cycle: one frame of everything a viewer draws (api.md), no kinematics left to do.
void Director::Impl::draw() {
  motion().world_poses(poses);
  Frame& f = frame;
  f.index = frames++;
  f.time = motion().time();
  f.step = motion().step();
  f.support = motion().support();
  const VecA& q = motion().q();
  const VecA& qd = motion().qd();
  const VecA& P = motion().torque();
  const VecA& qdd = motion().qdd();
  f.power = 0.0;
  for (int j = 0; j < kActuated; ++j) {
    f.q[j] = q[j];
    f.qd[j] = qd[j];
    f.qdd[j] = qdd[j];
    f.torque[j] = P[j];
    f.joint_power[j] = P[j] * qd[j];  // p_i = P_i q̇_i
    f.power += std::abs(f.joint_power[j]);
  }
  for (std::size_t l = 0; l < poses.size(); ++l) f.links[l] = link_pose_of(poses[l]);
  f.zmp = array_of(motion().zmp_world());
  f.com = array_of(motion().com_world());
  f.pen = array_of(poses[robot.model.pen_link] * robot.model.pen.translation());
  f.push = array_of(motion().push_force());
  f.walk = motion().walk_state();
  f.tipping = motion().fallen();
  f.speed = speed;
  f.paused = paused;
  f.mismatch = mismatch;
  f.noise = noise;
  f.controller = controller_settings;
  f.controller_misses = controller_status.misses;
}

void Director::Impl::publish() {
  producer.drawer.watch = drawer_watch / rates.display;
  producer.motion.watch = static_cast<double>(modules.motion_watch()) / rates.motion;
  producer.world.watch = static_cast<double>(modules.world_watch()) / rates.world;
  std::lock_guard<std::mutex> lock(shared_mutex);
  const long overruns = shared_stats.overruns;  // run() counts them there
  shared_stats = producer;
  shared_stats.overruns = overruns;
  SimStatus& s = shared_status;
  s.paused = paused;
  s.speed = speed;
  s.step = motion().step();
  s.support = motion().support();
  if (s.walk != motion().walk_state()) {  // copied only when it changes
    s.fall = motion().fall();
    s.tipping_reason = motion().reason();
  }
  s.walk = motion().walk_state();
  s.tipping = motion().fallen();
  s.time = motion().time();
  if (s.gait != motion().gait()) s.gait = motion().gait();
  s.next = motion().next_gait();
  s.plan_steps = motion().plan_steps();
  s.controller = controller_status;
  s.mismatch = mismatch;
  s.noise = noise;
}

Command set_noise_command(const SensorNoise* noise) {
  Command c;
  c.kind = Command::set_noise;
  if (noise) {
    validate(*noise);
    c.noise = std::make_shared<const SensorNoise>(*noise);
  }
  return c;
}

Command set_mismatch_command(const Model& model, const ModelMismatch& mismatch) {
  Command c;
  c.kind = Command::set_mismatch;
  if (!mismatch.empty()) {
    c.simulated = std::make_shared<const Model>(mismatched(model, mismatch));
    c.mismatch = std::make_shared<const ModelMismatch>(mismatch);
  }
  return c;
}

Director::Director(const Robot& robot, std::shared_ptr<const Solution> gait, DirectorRates rates, Control control,
                   const Model* simulated)
    : impl_(std::make_unique<Impl>(robot, std::move(gait), rates, control, simulated)) {}

Director::~Director() = default;

void Director::post(Command command) {
  check_command(command, impl_->rates.motion);
  impl_->mailbox.post(std::move(command));
}

const Frame& Director::tick() {
  Impl& loop = *impl_;
  const double cpu0 = thread_cpu_seconds(), wall0 = wall_seconds();
  loop.take_mail();
  const std::array<double, 2> modules = loop.run_modules();
  loop.draw();
  ++loop.producer.ticks;
  ++loop.producer.drawer.cycles;
  // The tick's CPU time, shared by steady-clock time: the Drawer's share is the mailbox and the frame.
  const double cpu = thread_cpu_seconds() - cpu0, wall = wall_seconds() - wall0;
  const double motion = wall > 0.0 ? cpu * modules[0] / wall : 0.0, world = wall > 0.0 ? cpu * modules[1] / wall : 0.0;
  loop.producer.motion.cpu_seconds += motion;
  loop.producer.world.cpu_seconds += world;
  loop.producer.drawer.cpu_seconds += std::max(0.0, cpu - motion - world);
  loop.publish();
  for (const auto& callback : loop.taken) callback();  // status() shows them now
  loop.taken.clear();
  return loop.frame;
}

void Director::run(const std::atomic<bool>& stop, const std::function<void(const Frame&)>& on_frame) {
  using Clock = std::chrono::steady_clock;
  Clock::time_point deadline = Clock::now();
  while (!stop.load()) {
    const Frame& f = tick();
    if (on_frame) on_frame(f);
    // A display period of wall time, whatever the speed: the frame rate a viewer sees.
    deadline += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / impl_->rates.display));
    const Clock::time_point now = Clock::now();
    if (now > deadline) {  // late: counted, and the schedule restarts from now rather than catching up
      std::lock_guard<std::mutex> lock(impl_->shared_mutex);
      ++impl_->shared_stats.overruns;
      deadline = now;
    } else {
      std::this_thread::sleep_until(deadline);
    }
  }
}

SimStatus Director::status() const {
  std::lock_guard<std::mutex> lock(impl_->shared_mutex);
  return impl_->shared_status;
}

ProducerStats Director::stats() const {
  std::lock_guard<std::mutex> lock(impl_->shared_mutex);
  return impl_->shared_stats;
}

const DirectorRates& Director::rates() const { return impl_->rates; }

}  // namespace bopbop
