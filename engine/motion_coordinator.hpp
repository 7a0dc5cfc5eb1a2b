#pragma once
// The paper's second stage (abstract; section 3.4): the torques solved off-line "are passed to the
// dynamics simulation module, which generates online the joint angular positions and velocities".
// This is that module, the Motion Coordinator's work: forward dynamics H q̈ = P - h with the support
// foot held (forward_dynamics.hpp), the torques from the balance controller (balance.hpp) on the
// solved gait's reference, integrated at the motion rate, step after step, on the ground of BopBop
// World, until the walk ends in a fall (fall.hpp) (docs/online.md).
//
// Joint vectors here are in the actuated order (model.hpp): they name physical joints, so the state
// needs no change at a step boundary; what changes is the tree (the other foot is held) and the
// nominal, which for a left-support step is the solved right-support step mirrored (legs swapped,
// waist roll negated: W = diag(+1, -1) on (pitch, roll)).
#include "balance.hpp"
#include "fall.hpp"
#include "nominal.hpp"
#include "world.hpp"
#include "zmp.hpp"

#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace bopbop {

/// The joint-space tracking feedback (Control::tracking): P = P_ff + H_aa(q) (w^2 e + 2 zeta w ė),
/// e = q_ref - q. The inertia weighting gives every joint error the same closed loop,
/// ë + 2 zeta w ė + w^2 e = 0 near the nominal, whatever the joint's inertia.
struct TrackingGains {
  double frequency = 10.0;  // Hz, w = 2 pi frequency
  double damping = 1.0;     // zeta: critically damped
};

/// Where the torques come from.
enum class Control {
  open_loop,  // the solved torques alone (unstable: docs/online.md, "Open loop")
  tracking,   // the solved torques and the joint-space tracking feedback
  balance,    // the balance controller (balance.hpp): legs tracked, waist keeping the ZMP
};

/// How the Motion Coordinator integrates and what it feeds back.
struct OnlineSettings {
  double rate = 1000.0;  // Hz: motion steps per simulated second (fixed-step RK4, h = 1 / rate)
  Control control = Control::balance;
  TrackingGains gains;                           // Control::tracking
  BalanceGains balance;                          // Control::balance
  static constexpr Range kRate{200.0, 20000.0};  // Hz, accepted rates
};

/// What an external controller adds (engine/sensors.hpp gives it what it reads): torques on top of
/// the solved ones, held until the next change (zero-order hold), with or without the built-in
/// feedback of OnlineSettings::control.
/// What the built-in feedback's sensors read wrong this motion cycle (sensors.hpp: the readings
/// less the truth), held over the cycle: the feedback computes with q + q, q̇ + qd and the sensed
/// ZMP + zmp. All zero: it reads the true state.
struct SensorError {
  VecA q = VecA::Zero(), qd = VecA::Zero();  // rad, rad/s, actuated order
  Vec2 zmp = Vec2::Zero();                   // m, support-foot frame
};

struct ExternalTorque {
  VecA added = VecA::Zero();  // N m, actuated order
  bool feedback = true;       // false: P = P_ff + added, the built-in feedback off
};

/// Whether the robot walks, is falling (Topple, fall.hpp), or lies where it fell.
enum class WalkState { walking, falling, fallen };
/// "walking", "falling", "fallen".
const char* walk_state_name(WalkState state);

/// Limits of a push on the trunk (the Director refuses others): the force's norm (N)...
constexpr double kMaxPushForce = 1000.0;  // N
/// ... and its duration (s).
constexpr double kMaxPushDuration = 5.0;  // s

/// How far a landing may miss the ground and still be taken as a foot put down flat (m, rad).
constexpr double kLandingHeight = 0.005, kLandingTilt = 0.05;

/// Each link's world pose at a step boundary, from the old support tree and from the new one:
/// continuity of the walk is that these agree.
struct Boundary {
  double time = -1.0;               // s, -1 before the first boundary
  std::vector<Pose> before, after;  // one per Model::links entry
};

/// The paper's Motion Coordinator (online stage): forward dynamics of the walk, one motion cycle
/// at a time, step after step. `model` and `world` must outlive it.
class MotionCoordinator {
 public:
  /// Walks `gait` from its solved initial state, right foot flat with its sole centre at the world
  /// origin.
  /// @throws ParameterError naming "motion_rate" when settings.rate is outside kRate (200 to
  ///   20000 Hz), or "gait" for a gait Nominal refuses.
  /// `model` is the one `gait` was solved on and the feedback computes with; `simulated`, when
  /// given, is the robot whose dynamics are integrated instead (model uncertainty: the same links
  /// and joints, other masses, inertias or mass centres, model_mismatch.hpp). Both must outlive it.
  /// @throws std::logic_error when a Model link is carried by no tree body (a broken Model).
  MotionCoordinator(const Model& model, const World& world, std::shared_ptr<const Solution> gait,
                    OnlineSettings settings = {}, const Model* simulated = nullptr);

  /// One motion cycle: 1 / rate of simulated time (sub-stepped at ZMP breakpoints, the step
  /// boundary and the end of a push), then the sample: torques, ZMP, and the checks that end the
  /// walk. Falling, the cycle turns the robot about the sole's edge instead; lying, it does nothing
  /// (the time stops). Throws nothing of its own: a failure is a fall, with its fall().
  void cycle();

  /// Walks the gaits of `plan` one step each from the next step boundary on, then the last one
  /// for good (a planned gait change: gait_change.hpp). A plan given while another waits replaces it.
  /// @throws ParameterError naming "gait" for a gait Nominal refuses, or an empty plan (nothing changes then).
  void set_gait(const std::vector<std::shared_ptr<const Solution>>& plan);
  /// Pushes the trunk's mass centre with `force` (N, world frame) for `duration` (s) from now;
  /// unchecked here (the Director checks the limits). Throws nothing.
  void push(const Vec3& force, double duration);
  /// Back to the start of the current gait, at the origin, time 0 (a waiting plan is dropped).
  void reset();
  /// Back to the start, at the origin, time 0, walking `gait` from its solved initial state.
  /// @throws ParameterError naming "gait" for a gait Nominal refuses (nothing changes then).
  void restart(std::shared_ptr<const Solution> gait);
  /// From the next motion cycle on, the torques are the control's plus `command`'s (held until
  /// the next call; the default ExternalTorque is the built-in control alone). Throws nothing.
  void set_external(const ExternalTorque& command);
  /// From the next motion cycle on, the robot simulated is `simulated` (the same links and joints
  /// as the model, other mass properties: model_mismatch.hpp), or the model itself when null; the
  /// state carries over. It must outlive its use, and a fall in progress keeps turning the robot
  /// it began with. Throws nothing.
  void simulate(const Model* simulated);
  const ExternalTorque& external() const { return external_; }
  /// From the next motion cycle, the built-in feedback reads with `error` (noisy sensors); zero
  /// after a reset or restart. Throws nothing.
  void set_sensor_error(const SensorError& error);
  /// The walk ends (BopBop World: a stumble) for `cause`, `what` saying it in words; no-op after a fall.
  void stop(Fall::Cause cause, const std::string& what);

  /// Motion cycles since the start (or the last reset).
  long cycles() const { return cycles_; }
  /// s since the start.
  double time() const { return time_; }
  /// s since the current step began.
  double step_time() const { return time_ - step_start_; }
  /// Steps completed since the start.
  long step() const { return step_; }
  /// The current support foot.
  Side support() const { return support_; }
  /// True once the walk has stopped (falling or fallen).
  bool fallen() const { return walk_ != WalkState::walking; }
  WalkState walk_state() const { return walk_; }
  /// How it fell, once it has.
  const std::optional<Fall>& fall() const { return fall_; }
  /// Why it fell, in words ("" while walking).
  const std::string& reason() const;
  /// The gait being walked.
  const std::shared_ptr<const Solution>& gait() const { return gait_->solution(); }
  /// The gait a waiting plan ends with, or null.
  std::shared_ptr<const Solution> next_gait() const { return plan_.empty() ? nullptr : plan_.back()->solution(); }
  /// Steps left until the plan's last gait is walked (0 with no plan).
  int plan_steps() const { return static_cast<int>(plan_.size()); }
  /// The settings given at construction.
  const OnlineSettings& settings() const { return settings_; }

  /// The last sample (state at time()): joint angles (rad) and rates (rad/s), actuated order.
  const VecA& q() const { return q_; }
  /// See q(): rad/s.
  const VecA& qd() const { return qd_; }
  /// The applied torques (N m), actuated order.
  const VecA& torque() const { return torque_; }
  /// The joint accelerations of the last sample (rad/s^2), actuated order.
  const VecA& qdd() const { return qdd_; }
  /// The push acting on the trunk's mass centre now (N, world frame); zero when none.
  Vec3 push_force() const { return push_end_ > time_ ? push_force_ : Vec3::Zero(); }
  /// What the torques add to the solved ones (N m), actuated order: the feedback's part.
  const VecA& feedback() const { return feedback_; }
  /// Where the balance controller meant the ZMP to be at the last sample (support-foot frame, m).
  const Vec2& commanded_zmp() const { return commanded_zmp_; }
  /// The ZMP from the floor's wrench, support-foot frame (m).
  Vec2 zmp() const { return zmp_; }
  /// The ZMP in the world frame (m), on the support sole's plane; falling, the edge it turns on.
  Vec3 zmp_world() const { return topple_ ? topple_->pivot() : Vec3(origin_ + Vec3(zmp_.x(), zmp_.y(), 0.0)); }
  /// What the floor exerts on the robot, [n_O (N m); f (N)] in the support-foot frame.
  const Vec6& floor_wrench() const { return floor_wrench_; }
  /// The whole robot's centre of mass, world frame (m).
  Vec3 com_world() const;
  /// World position of the support sole centre (m): the support-foot frame's origin.
  const Vec3& support_origin() const { return origin_; }
  /// The held foot's roll and pitch (rad): the pseudo-joints' locked angles.
  const Vec2& floor_angles() const { return floor_; }
  /// What the feedback tracks now (rad, rad/s, N m; actuated order).
  NominalPoint reference() const;

  /// World pose (m) of every Model link, in Model::links order (out resized once); falling, as
  /// the robot turns over the edge.
  void world_poses(std::vector<Pose>& out) const;
  /// The trunk link's world pose (m), falling as it turns over the edge.
  Pose trunk_pose() const;
  /// The trunk's angular velocity, world frame (rad/s): sum of e_j q̇_j from the held foot up
  /// (kinematics.hpp's stage 3); zero once the walk has stopped.
  Vec3 trunk_angular_velocity() const;
  /// The four bottom corners of foot `foot`'s sole, world frame (m).
  SoleCorners sole_corners(Side foot) const;
  /// The link poses at the last step boundary (time -1 before the first).
  const Boundary& last_boundary() const { return boundary_; }

 private:
  struct Carrier {
    int body = -1;
    Pose in_body = Pose::Identity();  // the link frame in the tree body's frame
  };
  // The reference's offset after a step boundary: it starts where the old one ended and fades
  // into the new nominal over the first step (quintic, C2): q_ref = q_nom + dq H0(tau) + dv D H1(tau).
  struct Blend {
    VecA dq = VecA::Zero(), dv = VecA::Zero();
    double duration = 0.0;
  };

  const SupportTree& tree() const { return model_->support_tree(support_); }  // the simulated robot's
  const SupportTree& controller_tree() const {  // the model's the controller computes with
    return (controller_model_ ? controller_model_ : model_)->support_tree(support_);
  }
  void start(std::shared_ptr<const Nominal> gait);
  void substep(double t0, double dt, bool pushed);
  bool evaluate(const NominalPoint& ref, bool pushed, const VecA& q, const VecA& qd, ForwardDynamicsData& d, VecA& qdd,
                VecA& torque, Vec6* floor, Vec2* commanded_zmp) const;
  bool control_torques(const NominalPoint& ref, const VecA& q, const VecA& qd, const ForwardDynamicsData& d,
                       VecA& torque, Vec2* commanded_zmp) const;
  void reference_at(double t, int segment, NominalPoint& out) const;
  void sample();
  void step_boundary(double t);
  void fall_over(const Fall& fall);
  void end_walk(Fall::Cause cause, const std::string& what);  // a fall of that cause, from the current state
  void topple_cycle();
  Vec2 com_over_sole() const;                  // the centre of mass seen from the support sole's centre (m)
  void kinematics(TreeKinematics& kin) const;  // link frames of the current state
  Pose world_pose(const TreeKinematics& kin, Side support, int link) const;
  void record(const TreeKinematics& kin, std::vector<Pose>& out) const;

  const Model* model_;             // the robot simulated: its dynamics, mass centre, poses and falls
  const Model* controller_model_;  // the model the controller computes with, when it is not model_ (else null)
  const World& world_;
  OnlineSettings settings_;
  double omega_;                                 // rad/s, 2 pi gains.frequency
  std::array<std::vector<Carrier>, 2> carrier_;  // by support side, one per link
  std::array<Vec3, 2> sole_centre_;              // in each foot's link frame, by side
  double ankle_compensation_;                    // support-ankle reference change per rad of held-foot pitch

  std::shared_ptr<const Nominal> gait_;
  std::deque<std::shared_ptr<const Nominal>> plan_;  // one per step from the next boundary
  long cycles_ = 0;
  double time_ = 0.0, step_start_ = 0.0;
  long step_ = 0;
  Side support_ = Side::right;
  int segment_ = 0;
  VecA q_, qd_;
  Vec2 floor_ = Vec2::Zero();
  Vec3 origin_ = Vec3::Zero();
  Blend blend_;
  Vec3 push_force_ = Vec3::Zero();
  double push_end_ = -std::numeric_limits<double>::infinity();
  ExternalTorque external_;
  SensorError sensor_error_;
  BalanceSensing sensing_;  // the balance controller's ZMP correction, from the last sample
  WalkState walk_ = WalkState::walking;
  std::optional<Fall> fall_;
  std::optional<Topple> topple_;

  VecA qdd_, torque_, feedback_;
  Vec6 floor_wrench_ = Vec6::Zero();
  Vec2 zmp_ = Vec2::Zero(), commanded_zmp_ = Vec2::Zero();
  bool sample_fresh_ = false;  // qdd_ is k1 of the next RK4 step
  ForwardDynamicsData stage_, current_;
  Boundary boundary_;
};

}  // namespace bopbop
