#include "offline_stage.hpp"

#include "newton_euler.hpp"
#include "urdf.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

namespace bopbop {

namespace {

// Everything one sample records, computed from the tree state by the independent Newton-Euler
// pass (torques, and the ZMP from the floor's wrench) and by forward kinematics.
class Sampler {
 public:
  Sampler(const Model& model, const SupportTree& tree, const TrunkSystem& system, Samples& out)
      : model_(model), tree_(tree), system_(system), out_(out) {}

  void operator()(double t, const Vector<2>& qx, const Vector<2>& qxd, const Vector<2>& qxdd) {
    VecN q, qd, qdd;
    system_.tree_state(t, qx, qxd, qxdd, q, qd, qdd);
    const VecTree tau = inverse_dynamics(tree_, q, qd, qdd, rnea_);
    link_frames(tree_, q, kin_);
    JointValues jq, jqd, jqdd, torque, power;
    for (int j = 0; j < kActuated; ++j) {
      const int dof = tree_.dof_of[j];
      jq[j] = q[dof];
      jqd[j] = qd[dof];
      jqdd[j] = qdd[dof];
      torque[j] = tau[dof];
      power[j] = tau[dof] * qd[dof];  // p_i = P_i q̇_i
    }
    out_.t.push_back(t);
    out_.q.push_back(jq);
    out_.qd.push_back(jqd);
    out_.qdd.push_back(jqdd);
    out_.torque.push_back(torque);
    out_.power.push_back(power);
    const Vec2 zmp = zmp_from_floor_wrench(rnea_.floor_wrench);
    out_.zmp.push_back({zmp.x(), zmp.y()});
    Vec3 com = Vec3::Zero();
    for (int j = 0; j < kDof; ++j) com += tree_.body[j].inertia.mass * kin_.link[j].com;
    com /= model_.mass;
    out_.com.push_back({com.x(), com.y(), com.z()});
    const Vec3 pen = (link_pose(tree_, kin_, tree_.dof_of[waist_roll]) * model_.pen).translation();
    out_.pen.push_back({pen.x(), pen.y(), pen.z()});
    const Vec3 trunk_axis = kin_.link[tree_.dof_of[waist_roll]].R.col(2);
    trunk_axis_.push_back(trunk_axis);
    const Vec2 scheduled = system_.zmp_at(t).head<2>();
    zmp_deviation_ = std::max(zmp_deviation_, (zmp - scheduled).norm());
  }

  void reserve(std::size_t n) {
    for (auto* v : {&out_.q, &out_.qd, &out_.qdd, &out_.torque, &out_.power}) v->reserve(n);
    out_.t.reserve(n);
    out_.zmp.reserve(n);
    out_.com.reserve(n);
    out_.pen.reserve(n);
    trunk_axis_.reserve(n);
  }

  const std::vector<Vec3>& trunk_axes() const { return trunk_axis_; }
  double zmp_deviation() const { return zmp_deviation_; }

 private:
  const Model& model_;
  const SupportTree& tree_;
  const TrunkSystem& system_;
  Samples& out_;
  NewtonEulerData rnea_;
  TreeKinematics kin_;
  std::vector<Vec3> trunk_axis_;
  double zmp_deviation_ = 0.0;
};

// A gait whose waist leaves its URDF limits is not one BopBop can walk.
void check_trunk_limits(const Model& model, const Samples& samples) {
  for (int j : {waist_pitch, waist_roll}) {
    const Joint& joint = model.joints[j];
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const double q = samples.q[k][j];
      if (q >= joint.lower && q <= joint.upper) continue;
      std::ostringstream out;
      out << "the trunk leaves its joint limits: " << joint.name << " reaches " << q << " rad at t = " << samples.t[k]
          << " s (limits " << joint.lower << " to " << joint.upper << " rad)";
      throw InfeasibleGait(out.str());
    }
  }
}

void trunk_inclination(const std::vector<Vec3>& axes, Summary& s) {
  double pitch_sum = 0.0, inclination_sum = 0.0;
  for (const Vec3& z : axes) {
    const double pitch = std::atan2(z.x(), z.z());  // + forward
    const double roll = std::atan2(z.y(), z.z());   // + towards the robot's left
    pitch_sum += pitch;
    inclination_sum += std::acos(std::min(1.0, z.z()));
    s.trunk_pitch_max = std::max(s.trunk_pitch_max, std::abs(pitch));
    s.trunk_roll_max = std::max(s.trunk_roll_max, std::abs(roll));
  }
  s.trunk_pitch_mean = pitch_sum / static_cast<double>(axes.size());
  s.trunk_inclination_mean = inclination_sum / static_cast<double>(axes.size());
}

}  // namespace

Robot load_robot(const std::string& models_dir) { return robot_from_urdf(models_dir, models_dir + "/" + kBodyFile); }

Robot make_robot(const std::string& models_dir, const BodyParameters& body) {
  std::string urdf = body_urdf(body, load_anthropometry(models_dir + "/" + kAnthropometryFile));
  Model model = model_from_urdf(urdf, "the generated body (engine/body.cpp)");
  return Robot{std::move(model), load_human_gait(models_dir + "/" + kHumanGaitFile), std::move(urdf)};
}

Robot robot_from_urdf(const std::string& models_dir, const std::string& urdf_path) {
  return robot_from_urdf_text(models_dir, read_model_file(urdf_path), urdf_path);
}

Robot robot_from_urdf_text(const std::string& models_dir, std::string urdf, const std::string& source) {
  Model model = model_from_urdf(urdf, source);
  return Robot{std::move(model), load_human_gait(models_dir + "/" + kHumanGaitFile), std::move(urdf)};
}

void summarize(const Samples& samples, const GaitParameters& gait, Summary& s) {
  const std::size_t n = samples.size();
  // Power sums per sample, then their trapezoidal time integrals over the step.
  double required = 0, positive = 0, signed_sum = 0, previous[3] = {0, 0, 0};
  double pen_y_min = INFINITY, pen_y_max = -INFINITY, pen_x_min = INFINITY, pen_x_max = -INFINITY;
  s.peak_power = 0;
  for (std::size_t k = 0; k < n; ++k) {
    double p_req = 0, p_pos = 0, p_sig = 0;
    for (int j = 0; j < kActuated; ++j) {
      const double p = samples.power[k][j];
      p_req += std::abs(p);
      p_pos += std::max(p, 0.0);
      p_sig += p;
    }
    s.peak_power = std::max(s.peak_power, p_req);
    if (k > 0) {
      const double dt = samples.t[k] - samples.t[k - 1];
      required += 0.5 * dt * (p_req + previous[0]);
      positive += 0.5 * dt * (p_pos + previous[1]);
      signed_sum += 0.5 * dt * (p_sig + previous[2]);
    }
    previous[0] = p_req;
    previous[1] = p_pos;
    previous[2] = p_sig;
    const double advance = gait.step_length * samples.t[k] / gait.step_period;  // uniform progression
    pen_x_min = std::min(pen_x_min, samples.pen[k][0] - advance);
    pen_x_max = std::max(pen_x_max, samples.pen[k][0] - advance);
    pen_y_min = std::min(pen_y_min, samples.pen[k][1]);
    pen_y_max = std::max(pen_y_max, samples.pen[k][1]);
  }
  const double T = gait.step_period;
  s.mean_power = required / T;
  s.mean_positive_power = positive / T;
  s.mean_signed_power = signed_sum / T;
  s.energy_per_step = required;
  s.energy_per_metre = required / gait.step_length;
  s.pen_lateral_excursion = pen_y_max - pen_y_min;
  s.pen_forward_excursion = pen_x_max - pen_x_min;
}

Solution solve_gait(const Model& model, const HumanGait& human, const GaitParameters& gait,
                    const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  validate(gait, model.sole);
  check_range("rate", options.rate, SolveOptions::kRate, "Hz");
  Solution sol;
  sol.gait = gait;
  sol.support = Side::right;
  const SupportTree& tree = model.support_tree(sol.support);
  const LegMotion legs(model.leg, human, gait.step_length, gait.step_period);
  TrunkSystem system(tree, legs, gait.zmp_schedule);
  StepFlow flow(system, gait.step_period, options.shooting.integration);

  const double interval = 1.0 / options.rate;
  const std::size_t n_samples = static_cast<std::size_t>(gait.step_period * options.rate) + 2;
  TrunkSamples trunk;
  trunk.reserve(n_samples);
  const PeriodicGait periodic = options.warm_start
                                    ? solve_periodic(flow, options.shooting, options.warm_start->initial_state,
                                                     options.warm_start->sensitivity, interval, trunk)
                                    : solve_periodic(flow, options.shooting, interval, trunk);
  if (!periodic.converged) throw InfeasibleGait("no periodic gait found: " + periodic.reason);
  sol.initial_state = periodic.initial;
  sol.sensitivity = periodic.sensitivity;

  Sampler sampler(model, tree, system, sol.samples);
  sampler.reserve(n_samples);
  for (std::size_t k = 0; k < trunk.t.size(); ++k) sampler(trunk.t[k], trunk.q[k], trunk.qd[k], trunk.qdd[k]);
  check_trunk_limits(model, sol.samples);

  Summary& s = sol.summary;
  summarize(sol.samples, gait, s);
  trunk_inclination(sampler.trunk_axes(), s);
  s.zmp_deviation_max = sampler.zmp_deviation();
  s.converged = true;
  s.iterations = periodic.iterations;
  s.residual = periodic.residual;
  s.evaluations = system.evaluations();
  s.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sol;
}

}  // namespace bopbop
