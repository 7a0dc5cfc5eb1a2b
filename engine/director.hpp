#pragma once
// The paper's program team (section 3): the Director runs the loop and keeps the Drawer (frame
// producer, display rate), the Motion Coordinator (online dynamics, motion rate) and BopBop
// World (the ground, world rate) on their own sampling rates with synchronised watches; the
// Writer's commands arrive in a mailbox, urgent ones first; the Producer keeps statistics.
// No networking here and no threads of its own: the server runs run() on a thread of its choice,
// or a test calls tick() directly.
#include "controller_port.hpp"
#include "model_mismatch.hpp"
#include "modules.hpp"
#include "offline_stage.hpp"
#include "solution.hpp"

#include <array>
#include <atomic>
#include <functional>
#include <future>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace bopbop {

/// The speed factors the Director paces its loop with (simulated time over wall time, no unit).
constexpr Range kSpeedFactor{0.1, 4.0};

/// A link's world pose in a frame: position (m) and orientation as a unit quaternion (w, x, y, z).
struct LinkPose {
  std::array<double, 3> position{};                         // m, world frame
  std::array<double, 4> orientation{{1.0, 0.0, 0.0, 0.0}};  // unit quaternion (w, x, y, z)
};

/// One state frame (api.md, WebSocket): everything a viewer draws, no kinematics left to do.
/// World frame: x forward, y left, z up; the walk starts with the right foot's sole centre at the origin.
struct Frame {
  long index = 0;                             // frames produced since the start (or the last reset)
  double time = 0.0;                          // s, simulation time
  long step = 0;                              // step index since the start
  Side support = Side::right;                 // support foot of the current step
  JointValues q{}, qd{};                      // rad, rad/s, actuated order (kActuatedNames)
  JointValues torque{};                       // N m, applied, actuated order
  std::vector<LinkPose> links;                // one per Model::links entry, same order
  std::array<double, 3> zmp{}, com{}, pen{};  // m, world; zmp recomputed from the simulated motion
  double power = 0.0;                         // W, required: sum |P_i q̇_i|
  JointValues joint_power{};                  // W, P_i q̇_i
  JointValues qdd{};                          // rad/s^2, actuated order
  std::array<double, 3> push{};               // N, world: the push acting on the trunk now, zero when none
  WalkState walk = WalkState::walking;        // walking, falling (turning over the sole's edge) or fallen
  bool tipping = false;                       // the walk has stopped: walk is falling or fallen
  double speed = 1.0;                         // the speed factor in force
  bool paused = false;
  std::shared_ptr<const ModelMismatch> mismatch;  // how the robot simulated differs from the model (null: it does not)
  std::shared_ptr<const SensorNoise> noise;       // the built-in feedback's sensors' noise (null: none)
  // The external controller's terms while one is in charge (null: the built-in control).
  std::shared_ptr<const ControllerSettings> controller;
  long controller_misses = 0;  // its missed deadlines since it took charge
};

/// A copy of the walk taken between two ticks: the modules under their watches, and the Drawer's.
struct Snapshot {
  Modules modules;
  double drawer_watch = 0.0;  // simulated display periods since the start or the last reset (s × display rate)
  std::vector<std::shared_ptr<const Model>> robots;  // the mismatched robots `modules` simulates, kept alive
};

/// Commands of the mailbox (the Writer's texts). Pause, reset, restart and snapshot are urgent:
/// they overtake the normal ones waiting in the mailbox. Director::post() checks the fields its kind uses.
struct Command {
  /// What the command does:
  ///   set_gait  walk `plan` from the next step boundary, one gait a step, the last for good;
  ///   restart   back to the start, walking `plan`'s last gait (a gait given while the robot lies fallen);
  ///   snapshot  a copy of the Motion Coordinator's state, for simulating ahead (`snapshot` is fulfilled);
  ///   set_mismatch  from the next motion cycle, the robot simulated is `simulated` (made by
  ///               mismatched() of the Director's robot.model from `mismatch`), or, null, the model itself;
  ///   take_control  `controller` takes charge with `controller_settings` (ControllerPort), or, null,
  ///               the built-in control takes charge back;
  ///   set_noise   from the next motion cycle, the built-in feedback reads its sensors with `noise`
  ///               (encoders and the sole's pressure: sensors.hpp), or, null, the true state;
  ///   pause, resume, reset, speed (`speed_factor`), push (`force`, `duration`).
  enum Kind {
    set_gait,
    restart,
    snapshot,
    pause,
    resume,
    reset,
    speed,
    push,
    take_control,
    set_mismatch,
    set_noise
  } kind = pause;
  std::vector<std::shared_ptr<const Solution>> plan;    // set_gait, restart: solved gaits (solve off the loop)
  double speed_factor = 1.0;                            // speed: 0.1 to 4 (no unit)
  std::array<double, 3> force{};                        // push: N, world frame, on the trunk's mass centre
  double duration = 0.0;                                // push: s
  std::shared_ptr<std::promise<Snapshot>> snapshot_of;  // snapshot: fulfilled at the next tick
  std::shared_ptr<ControllerPort> controller;           // take_control: the one taking charge, or null
  ControllerSettings controller_settings;               // take_control: what it asked for
  std::shared_ptr<const Model> simulated;               // set_mismatch: the robot simulated, or null
  std::shared_ptr<const ModelMismatch> mismatch;        // set_mismatch: how it differs (for the status)
  std::shared_ptr<const SensorNoise> noise;             // set_noise: the noise, or null for none
  /// Any kind, optional: called on the loop's thread at the end of the tick that took the
  /// command, once status() shows what it did (a REST answer is sent from it, so that the next
  /// read sees its own write). Keep it short: it runs inside the tick.
  std::function<void()> taken;
  /// True for pause, reset, restart and snapshot.
  bool urgent() const { return kind == pause || kind == reset || kind == restart || kind == snapshot; }
};

/// The Producer's figures for one module (the Drawer, the Motion Coordinator or BopBop World).
struct ModuleStats {
  double cpu_seconds = 0.0;  // s, thread CPU time spent in the module's cycles
  long cycles = 0;           // since the start
  double watch = 0.0;        // s, the module's internal watch
};

/// The Producer's figures, readable at any time from any thread (Director::stats()).
struct ProducerStats {
  ModuleStats drawer, motion, world;
  long ticks = 0;
  long overruns = 0;                                    // ticks that took longer than their real-time budget
  long solves = 0;                                      // gaits taken (set_gait commands applied)
  double last_solve_time = 0.0, mean_solve_time = 0.0;  // s, of the solutions taken
  long commands = 0;
};

/// Who is in charge of the torques (SimStatus::controller).
struct ControllerStatus {
  bool external = false;         // an external controller (else the built-in control)
  ControllerSettings settings;   // what it asked for, while external
  long answers = 0, misses = 0;  // the one in charge's (else the last one's): answers applied, deadlines missed
  std::string released;          // why the last external controller was let go ("" before any)
};

/// The walk's state, readable at any time from any thread (Director::status()).
struct SimStatus {
  bool paused = false;
  double speed = 1.0;                    // the speed factor in force (no unit)
  long step = 0;                         // step index since the start
  Side support = Side::right;            // support foot of the current step
  WalkState walk = WalkState::walking;   // walking, falling or fallen
  bool tipping = false;                  // the walk has stopped (falling or fallen)
  std::string tipping_reason;            // why, in words ("" while walking): fall->message
  std::optional<Fall> fall;              // how it fell, once it has
  double time = 0.0;                     // s, simulation time
  std::shared_ptr<const Solution> gait;  // the gait being walked
  std::shared_ptr<const Solution> next;  // the gait a planned change ends with, if one waits
  int plan_steps = 0;                    // steps until `next` is walked (0: none waits)
  ControllerStatus controller;
  std::shared_ptr<const ModelMismatch> mismatch;  // how the robot simulated differs from the model (null: it does not)
  std::shared_ptr<const SensorNoise> noise;       // the built-in feedback's sensors' noise (null: none)
};

/// The set_mismatch command for a robot that differs from `model` as `mismatch` says (empty: the
/// model itself), its robot made here, off the Director's loop.
/// @throws ParameterError as mismatched() does, naming the entry's field.
Command set_mismatch_command(const Model& model, const ModelMismatch& mismatch);

/// The set_noise command for the built-in feedback's sensors with `noise`, or none (null), checked.
/// @throws ParameterError as validate(SensorNoise) does, naming "noise.<field>".
Command set_noise_command(const SensorNoise* noise);

/// Commands the mailbox holds at most: post() throws MailboxFull beyond.
constexpr std::size_t kMailboxCapacity = 1024;

/// The paper's Director (section 3): the loop that paces the Drawer, the Motion Coordinator and
/// BopBop World, and takes the Writer's commands from its mailbox.
class Director {
 public:
  /// Starts walking `gait` (solved) from its initial state, right foot on the ground at the origin.
  /// `robot` must outlive the Director.
  /// @throws ParameterError naming "display", "motion" or "world" when that rate is outside 1 to
  ///   1000 Hz, 200 to 20000 Hz or 1 to 10000 Hz, or "gait" for a gait it cannot walk (Nominal).
  /// `control` is where the Motion Coordinator's torques come from (the balance controller by default).
  /// `simulated`, when given, is the robot the online stage simulates instead of robot.model, which
  /// the gait was solved on and the feedback computes with (model uncertainty: mismatched() of
  /// robot.model); it must outlive the Director.
  Director(const Robot& robot, std::shared_ptr<const Solution> gait, DirectorRates rates = {},
           Control control = Control::balance, const Model* simulated = nullptr);
  ~Director();

  /// From any thread. Each tick takes every urgent command, then the oldest normal one (paper
  /// 3.2: "executes a command from the list of ready-to-execute commands").
  /// @throws ParameterError naming the field, before anything is posted: "speed" outside 0.1 to
  ///   4, "force" above kMaxPushForce (N, the force's norm), "duration" not in (0, kMaxPushDuration]
  ///   s, "gait" for a set_gait or restart with no gait or one that cannot be walked (Nominal),
  ///   "snapshot" for a snapshot with nothing to fulfil, "rate" or "noise.*" for a controller's
  ///   settings out of range (validate(ControllerSettings)).
  /// @throws MailboxFull when the mailbox holds kMailboxCapacity commands.
  void post(Command command);

  /// One display tick: take the mailbox, advance the Drawer's watch by speed / display of
  /// simulated time (none while paused), run the motion and the world until their watches catch
  /// up, and return the frame, then call the `taken` callbacks of the commands it took.
  /// Deterministic: no clock. The loop thread only. Throws no engine error (post() has checked
  /// the commands).
  const Frame& tick();

  /// Real-time loop until `stop` is set: tick(), hand the frame to `on_frame`, then sleep to the
  /// tick's deadline, 1 / display of wall time after the last whatever the speed (the display
  /// rate is a wall-clock rate; the speed sets how much simulated time a frame moves on); a late
  /// tick counts an overrun and the schedule moves on instead of stretching silently. What
  /// `on_frame` throws propagates.
  void run(const std::atomic<bool>& stop, const std::function<void(const Frame&)>& on_frame);

  /// A snapshot of the walk's state, refreshed at each tick; any thread.
  SimStatus status() const;
  /// A snapshot of the Producer's figures, refreshed at each tick (overruns as run() counts
  /// them); any thread.
  ProducerStats stats() const;
  /// The rates given at construction (Hz).
  const DirectorRates& rates() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bopbop
