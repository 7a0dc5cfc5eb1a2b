#include "periodic_gait.hpp"

#include <Eigen/LU>

#include <sstream>

namespace bopbop {

namespace {

const Vec4 kW(1.0, -1.0, 1.0, -1.0);  // diagonal of W (equation 11)

double max_norm(const Eigen::VectorXd& r) { return r.lpNorm<Eigen::Infinity>(); }

// Multiple shooting (Bock): unknowns z_k at t_k = kT/n, k = 0..n-1, and the residual
//   r_k = flow(t_k, t_k+1; z_k) - z_k+1 (k < n-1),   r_n-1 = flow(t_n-1, T; z_n-1) - W z_0,
// whose zero is the periodic gait. Each interval is short, so a rough guess is good enough.
class MultipleShooting {
 public:
  MultipleShooting(StepFlow& flow, int nodes, double fd_step)
      : flow_(flow), n_(nodes), fd_(fd_step), M_(static_cast<std::size_t>(nodes)) {}

  int size() const { return 4 * n_; }

  // r(Z); with jacobian, also J = dr/dZ, the interval sensitivities M_k by finite differences.
  bool residual(const Eigen::VectorXd& Z, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    if (J) J->setZero(size(), size());
    for (int k = 0; k < n_; ++k) {
      Vec4 end = Z.segment<4>(4 * k);
      Mat4& M = M_[static_cast<std::size_t>(k)];
      if (!(J ? flow_.advance_with_sensitivity(t(k), t(k + 1), end, M, fd_) : flow_.advance(t(k), t(k + 1), end)))
        return false;
      const bool last = k == n_ - 1;
      const Vec4 target = last ? Vec4(mirror(Z.segment<4>(0))) : Vec4(Z.segment<4>(4 * (k + 1)));
      r.segment<4>(4 * k) = end - target;
      if (!J) continue;
      J->block<4, 4>(4 * k, 4 * k) = M;
      const int next = last ? 0 : 4 * (k + 1);
      J->block<4, 4>(4 * k, next) -= last ? Mat4(kW.asDiagonal()) : Mat4::Identity();
    }
    return true;
  }

  // U of equation 13 by the chain rule: the product of the interval sensitivities.
  Mat4 step_sensitivity() const {
    Mat4 U = Mat4::Identity();
    for (const Mat4& M : M_) U = M * U;
    return U;
  }

 private:
  double t(int k) const { return flow_.period() * k / n_; }

  StepFlow& flow_;
  int n_;
  double fd_;
  std::vector<Mat4> M_;
};

// Broyden's rank-one update of a Jacobian estimate J after the step s changed the residual by
// dr: J += (dr - J s) s^T / (s^T s). It keeps a finite-difference J good along the way.
template <class Matrix, class Vector>
void broyden_update(Matrix& J, const Vector& s, const Vector& dr) {
  const double ss = s.squaredNorm();
  if (ss > 0.0) J += (dr - J * s) * s.transpose() / ss;
}

// Damped Newton on multiple shooting until its residual is below `tolerance`: one
// finite-difference Jacobian, then Broyden updates, refreshed when a step cannot be found.
bool shoot_multiple(MultipleShooting& ms, StepFlow& flow, Eigen::VectorXd& Z, double tolerance, int& iterations,
                    int max_iterations, std::string& reason) {
  const int n = ms.size();
  Eigen::VectorXd r(n), r_trial(n);
  Eigen::MatrixXd J(n, n);
  if (!ms.residual(Z, r, &J)) {
    reason = "the trunk cannot be integrated from an upright start: " + flow.why();
    return false;
  }
  bool fresh = true;  // J is a finite-difference one, not an update
  while (max_norm(r) > tolerance) {
    if (++iterations > max_iterations) {
      reason = "multiple shooting did not converge in " + std::to_string(max_iterations) + " iterations";
      return false;
    }
    const Eigen::VectorXd delta = -J.partialPivLu().solve(r);
    bool accepted = false;
    for (double lambda = 1.0; lambda >= 1.0 / 256; lambda *= 0.5) {  // backtracking line search
      const Eigen::VectorXd trial = Z + lambda * delta;
      if (ms.residual(trial, r_trial, nullptr) && max_norm(r_trial) < (1.0 - 0.25 * lambda) * max_norm(r)) {
        broyden_update(J, Eigen::VectorXd(lambda * delta), Eigen::VectorXd(r_trial - r));
        Z = trial;
        r = r_trial;
        accepted = true;
        break;
      }
    }
    if (accepted) {
      fresh = false;
    } else if (!fresh && ms.residual(Z, r, &J)) {
      fresh = true;  // the updated J had drifted: measure it again
    } else {
      reason = "multiple shooting stalled: no step reduces the periodicity residual (" + flow.why() + ")";
      return false;
    }
  }
  // The updated J is good enough to converge but not to hand on: measure the interval
  // sensitivities again at the solution, so that U (equation 13) is accurate for the
  // single-shooting polish and for gaits warm-started from this one.
  if (!ms.residual(Z, r, &J)) {
    reason = "the trunk cannot be integrated at the periodic gait: " + flow.why();
    return false;
  }
  return true;
}

// One full-step flow for the single-shooting loop; recording the samples when asked to, so that
// the flow that proves convergence is also the one whose samples are written.
bool full_step(StepFlow& flow, Vec4& z, TrunkSamples* record, double sample_interval) {
  if (!record) return flow.advance(0.0, flow.period(), z);
  record->clear();
  return flow.sample(z, sample_interval,
                     [record](double t, const Vector<2>& q, const Vector<2>& qd, const Vector<2>& qdd) {
                       record->add(t, q, qd, qdd);
                     });
}

// Where shoot_single() leaves z(0) once the residual is below its tolerance: at the state whose
// flow proved it (the full accuracy's loop, whose samples are that flow's), or one correction on
// (a coarse loop, whose last residual still says which way the periodic gait lies).
enum class Finish { at_proved_state, corrected };

// The paper's Newton loop (equations 12 to 14): correct z(0) by (U - W)^-1 (W z(0) - z(T)) until
// the residual is below `tolerance`. U comes from the caller (multiple shooting or a neighbouring
// gait), is kept up to date by Broyden updates, and is measured again (internal numerical
// differentiation) when the residual stops halving.
void shoot_single(StepFlow& flow, const ShootingSettings& settings, double tolerance, Finish finish, PeriodicGait& g,
                  TrunkSamples* record = nullptr, double sample_interval = 0.0) {
  g.converged = false;
  Vec4 zT = g.initial;
  Mat4 U = g.sensitivity;
  if (!full_step(flow, zT, record, sample_interval)) {
    g.reason = "the trunk cannot be integrated over the step: " + flow.why();
    return;
  }
  Mat4 J = U - Mat4(kW.asDiagonal());
  Vec4 G = zT - mirror(g.initial);  // equation 11's defect
  double previous = std::numeric_limits<double>::infinity();
  for (;;) {
    g.residual = G.lpNorm<Eigen::Infinity>();
    if (g.residual <= tolerance) {
      g.converged = true;
      g.sensitivity = J + Mat4(kW.asDiagonal());
      if (finish == Finish::corrected) g.initial -= J.partialPivLu().solve(G);  // equation 14, no flow after it
      return;
    }
    if (!std::isfinite(g.residual) || ++g.iterations > settings.max_iterations) {
      g.reason = "no convergence: periodicity residual " + std::to_string(g.residual) + " after " +
                 std::to_string(settings.max_iterations) + " iterations";
      return;
    }
    if (g.residual > 0.5 * previous) {  // Broyden's J has drifted: measure U again (equation 13)
      Vec4 z = g.initial;
      if (!flow.advance_with_sensitivity(0.0, flow.period(), z, U, settings.fd_step)) {
        g.reason = "the trunk cannot be integrated near the periodic gait: " + flow.why();
        return;
      }
      J = U - Mat4(kW.asDiagonal());
    }
    previous = g.residual;
    const Vec4 step = -J.partialPivLu().solve(G);
    Vec4 z = g.initial + step;
    if (!full_step(flow, z, record, sample_interval)) {
      g.reason = "Newton left the region where the trunk can be integrated: " + flow.why();
      return;
    }
    const Vec4 G_new = z - mirror(g.initial + step);
    broyden_update(J, step, Vec4(G_new - G));
    g.initial += step;
    zT = z;
    G = G_new;
  }
}

StepFlow coarse_flow_of(const StepFlow& flow, const ShootingSettings& settings) {
  CashKarpSettings coarse = flow.settings();
  coarse.rel_tol = std::max(coarse.rel_tol, settings.coarse_rel_tol);
  return flow.with_settings(coarse);
}

}  // namespace

Vec4 mirror(const Vec4& z) { return kW.cwiseProduct(z); }

bool StepFlow::check(CashKarpStatus status) {
  switch (status) {
    case CashKarpStatus::ok: return true;
    case CashKarpStatus::system_failed: why_ = system_.failure(); break;
    case CashKarpStatus::step_too_small: why_ = "the integrator's step fell below its minimum"; break;
    case CashKarpStatus::too_many_steps: why_ = "the integrator took too many steps"; break;
    case CashKarpStatus::invalid_argument: why_ = "invalid integration interval"; break;
  }
  std::ostringstream out;
  out << why_ << " (at t = " << stats_.t << " s)";
  why_ = out.str();
  return false;
}

bool StepFlow::advance(double t_a, double t_b, Vec4& z) {
  return run(t_a, t_b, z, 0.0, [](double, const Vector<2>&, const Vector<2>&, const Vector<2>&) {});
}

bool StepFlow::advance_with_sensitivity(double t_a, double t_b, Vec4& z, Mat4& M, double fd) {
  using Bundle = Vector<20>;  // [z, z + fd e_1, ..., z + fd e_4]
  Bundle y;
  for (int i = 0; i < 5; ++i) y.segment<4>(4 * i) = z + (i ? Vec4(fd * Vec4::Unit(i - 1)) : Vec4::Zero());
  const auto rhs = [this](double t, const Bundle& state, Bundle& dydt) {
    for (int i = 0; i < 5; ++i) {
      Vector<2> qdd;
      if (!system_(t, state.segment<2>(4 * i), state.segment<2>(4 * i + 2), qdd)) return false;
      dydt.segment<2>(4 * i) = state.segment<2>(4 * i + 2);
      dydt.segment<2>(4 * i + 2) = qdd;
    }
    return true;
  };
  const CashKarpStatus status = integrate(
      rhs, t_a, t_b, y, 0.0, system_.breakpoints(), system_.breakpoint_count(), [](double, const Bundle&) {}, settings_,
      stats_);
  if (!check(status)) return false;
  z = y.head<4>();
  for (int i = 0; i < 4; ++i) M.col(i) = (y.segment<4>(4 * (i + 1)) - z) / fd;
  return true;
}

PeriodicGait solve_periodic(StepFlow& flow, const ShootingSettings& settings, double sample_interval,
                            TrunkSamples& samples) {
  PeriodicGait g;
  // Multiple shooting on a coarser integration (its own error is what it needs to beat), then
  // the paper's single shooting on the full accuracy.
  StepFlow coarse = coarse_flow_of(flow, settings);
  MultipleShooting ms(coarse, settings.nodes, settings.fd_step);
  Eigen::VectorXd Z = Eigen::VectorXd::Zero(ms.size());  // upright, still trunk at every node
  if (!shoot_multiple(ms, coarse, Z, 10.0 * settings.coarse_rel_tol, g.iterations, settings.max_iterations, g.reason))
    return g;
  g.initial = Z.head<4>();
  g.sensitivity = ms.step_sensitivity();
  shoot_single(flow, settings, settings.tolerance, Finish::at_proved_state, g, &samples, sample_interval);
  return g;
}

PeriodicGait solve_periodic(StepFlow& flow, const ShootingSettings& settings, const Vec4& initial,
                            const Mat4& sensitivity, double sample_interval, TrunkSamples& samples) {
  PeriodicGait g;
  g.initial = initial;
  g.sensitivity = sensitivity;
  // Inexact Newton: the first corrections need only the coarse integration's accuracy.
  StepFlow coarse = coarse_flow_of(flow, settings);
  shoot_single(coarse, settings, settings.warm_handover, Finish::corrected, g);
  if (g.converged)
    shoot_single(flow, settings, settings.tolerance, Finish::at_proved_state, g, &samples, sample_interval);
  return g;
}

}  // namespace bopbop
