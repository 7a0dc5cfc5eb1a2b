#pragma once
// Paper 2.2.2, equations 11 to 14: the initial trunk state [qx; q̇x](0) for which the step ends
// where the next (mirrored) one starts, W [qx; q̇x](0) = [qx; q̇x](T), found by Newton's method
// with a finite-difference sensitivity matrix. The paper assumes "an approximate solution of the
// problem is known"; a cold start gets one by multiple shooting (physics.md explains why single
// shooting from an upright trunk diverges), a warm start takes the nearest solved gait's.
#include "cash_karp.hpp"
#include "semi_inverse.hpp"
#include "solution.hpp"

namespace bopbop {

/// How solve_periodic() shoots: tolerances, iteration bound, multiple-shooting nodes and the
/// integration settings. The trunk state z = [qx; q̇x] is in rad and rad/s.
struct ShootingSettings {
  double tolerance = 1e-9;       // converged when max |W z(0) - z(T)| is below it (rad, rad/s)
  int max_iterations = 40;       // Newton iterations over all phases
  int nodes = 6;                 // multiple-shooting intervals for a cold start: each is short enough
                                 // (T/6) that the trunk's instability grows an error only a few times
  double fd_step = 1e-6;         // finite-difference perturbation of the initial state (rad, rad/s)
  double coarse_rel_tol = 1e-7;  // integration tolerance while multiple shooting closes its gaps
  /// A warm start's periodicity residual (rad, rad/s) below which it leaves the coarse integration
  /// for the full one. Newton with a neighbour's sensitivity gains about two digits a flow, so from
  /// 1e-4 two full flows usually suffice; the legs' part of the second is mostly remembered from
  /// the first (TrunkSystem), which makes it cheaper than the coarse flow it replaces.
  double warm_handover = 1e-4;
  /// The final single shooting and the samples. rel_tol 1e-9 keeps the integration's own error
  /// on the step's end state (about 6e-10 on the reference gait) below the periodicity tolerance.
  CashKarpSettings integration = [] {
    CashKarpSettings s;
    s.rel_tol = 1e-9;
    return s;
  }();
};

/// W z: +1 for the pitch joint and its rate (same at both ends), -1 for roll (mirrored).
/// z = [waist pitch, waist roll, their rates] (rad, rad/s).
Vec4 mirror(const Vec4& z);

/// The trunk's flow over part of one step, piecewise over the ZMP schedule. Holds a reference
/// to `system`, which must outlive it. Its members report failures by returning false (the
/// reason in why()) and throw nothing of their own.
class StepFlow {
 public:
  /// step_period T (s); `settings` for every integration.
  StepFlow(TrunkSystem& system, double step_period, const CashKarpSettings& settings)
      : system_(system), period_(step_period), settings_(settings) {}

  /// z = [qx; q̇x] (rad, rad/s) from t_a to t_b (s). False when the trunk cannot be integrated
  /// (reason in why()).
  bool advance(double t_a, double t_b, Vec4& z);

  /// The same, and M = d z(t_b) / d z(t_a) (4 x 4) by internal numerical differentiation: the four
  /// perturbed states (by fd, rad or rad/s) ride in one ODE with the nominal one, so they share its
  /// steps and the difference quotients carry no step-selection noise.
  bool advance_with_sensitivity(double t_a, double t_b, Vec4& z, Mat4& M, double fd);

  /// From 0 to T with observer(t, qx, q̇x, q̈x) at every multiple of sample_interval (s) and at T.
  template <class Observer>
  bool sample(Vec4& z, double sample_interval, Observer&& observer);

  /// T (s).
  double period() const { return period_; }
  /// The integration settings.
  const CashKarpSettings& settings() const { return settings_; }
  /// The same flow with other integration settings.
  StepFlow with_settings(const CashKarpSettings& s) const { return StepFlow(system_, period_, s); }
  /// Why the last integration failed, with the time (s) it reached.
  const std::string& why() const { return why_; }
  /// The last integration's statistics.
  const CashKarpStats& stats() const { return stats_; }

 private:
  template <class Observer>
  bool run(double t_a, double t_b, Vec4& z, double sample_interval, Observer&& observer);
  bool check(CashKarpStatus status);

  TrunkSystem& system_;
  double period_;
  CashKarpSettings settings_;
  CashKarpStats stats_;
  std::string why_;
};

/// What solve_periodic() found.
struct PeriodicGait {
  bool converged = false;
  int iterations = 0;               // Newton iterations, all phases
  double residual = 0.0;            // max |W z(0) - z(T)| (rad, rad/s)
  Vec4 initial = Vec4::Zero();      // z(0) = [qx; q̇x](0) (rad, rad/s)
  Mat4 sensitivity = Mat4::Zero();  // U of equation 13: d z(T) / d z(0)
  std::string reason;               // why it did not converge
};

/// The trunk's trajectory at constant intervals: what the flow that proved convergence saw.
struct TrunkSamples {
  std::vector<double> t;         // s
  std::vector<Vec2> q, qd, qdd;  // waist (pitch, roll): rad, rad/s, rad/s^2
  /// Empties every vector (keeping their capacity).
  void clear() { t.clear(), q.clear(), qd.clear(), qdd.clear(); }
  /// Room for n samples in every vector.
  void reserve(std::size_t n) { t.reserve(n), q.reserve(n), qd.reserve(n), qdd.reserve(n); }
  /// Appends the sample at `time` (s): waist angles a (rad), rates b (rad/s), accelerations c (rad/s^2).
  void add(double time, const Vec2& a, const Vec2& b, const Vec2& c) {
    t.push_back(time), q.push_back(a), qd.push_back(b), qdd.push_back(c);
  }
};

/// Cold start: multiple shooting from an upright, still trunk, then the paper's single shooting.
/// `samples` receives the converged trajectory every sample_interval (s; reserve it first).
/// Failure is converged = false with a reason; throws nothing of its own.
PeriodicGait solve_periodic(StepFlow& flow, const ShootingSettings& settings, double sample_interval,
                            TrunkSamples& samples);
/// Warm start from a neighbouring gait's initial state (rad, rad/s) and sensitivity (Broyden-updated
/// Newton, measured again when it stalls; coarse integration first, then full accuracy).
/// Failure is converged = false with a reason; throws nothing of its own.
PeriodicGait solve_periodic(StepFlow& flow, const ShootingSettings& settings, const Vec4& initial,
                            const Mat4& sensitivity, double sample_interval, TrunkSamples& samples);

template <class Observer>
bool StepFlow::sample(Vec4& z, double sample_interval, Observer&& observer) {
  return run(0.0, period_, z, sample_interval, observer);
}

template <class Observer>
bool StepFlow::run(double t_a, double t_b, Vec4& z, double sample_interval, Observer&& observer) {
  Vector<2> q = z.head<2>(), qd = z.tail<2>();
  const CashKarpStatus status =
      integrate_second_order<2>(system_, t_a, t_b, q, qd, sample_interval, system_.breakpoints(),
                                system_.breakpoint_count(), observer, settings_, stats_);
  z << q, qd;
  return check(status);
}

}  // namespace bopbop
