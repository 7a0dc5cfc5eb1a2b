#pragma once
// Embedded Runge-Kutta 4(5) with the Cash-Karp coefficients and adaptive steps (paper section
// 3.4; the scheme of Numerical Recipes' rkck/rkqs, written here from the maths), with the two
// changes the paper names: second-order systems, and values saved at constant intervals
// whatever the internal step (physics.md, "Integration").
//
// Header-only and allocation-free: fixed-size Eigen vectors, the system and the observer are
// template parameters (no std::function), so nothing in integrate() touches the heap.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace bopbop {

/// A fixed-size state vector (dim N): no heap in the integrator's loop.
template <int N>
using Vector = Eigen::Matrix<double, N, 1>;

/// Error tolerances and step bounds of integrate(). Steps are in the system's time unit (s for
/// BopBop's trunk); integrate() returns invalid_argument unless rel_tol >= 0, abs_tol > 0,
/// min_step > 0 and first_step, max_step >= min_step.
struct CashKarpSettings {
  /// Per-component error test, max norm: |err_i| <= abs_tol + rel_tol * max(|y_i|, |y_new_i|), in
  /// the units of each component. rel_tol 1e-10: about 10 significant digits on trunk angles
  /// (~0.1 rad) and rates (~1 rad/s); abs_tol 1e-12 only matters for components passing through
  /// zero; it must be > 0.
  double rel_tol = 1e-10;
  double abs_tol = 1e-12;
  /// s. first_step 1 ms: the controller grows it by up to 5x per step, so a poor guess costs a few
  /// steps. min_step 1e-12: the controller proposing a smaller step stops with step_too_small.
  double first_step = 1e-3;
  double min_step = 1e-12;
  /// s. max_step 50 ms: a fifteenth of the paper's 0.75 s step period, so that no step can skip
  /// over a feature of the gait even where the error estimate happens to be small.
  double max_step = 0.05;
  /// Step attempts (accepted + rejected) before too_many_steps: a bound on the work, never a hang.
  int max_steps = 100000;
};

/// What one integrate() call did: step counts, system evaluations and the time reached.
struct CashKarpStats {
  int accepted = 0;
  int rejected = 0;
  int evaluations = 0;  // calls of the system, including the end-of-step ones
  double t = 0;         // s, the time reached: t1 when ok, else the time of y on return
};

/// How integrate() ended; it reports every failure this way and throws nothing of its own.
enum class CashKarpStatus {
  ok,
  system_failed,     // the system returned false; y is the last accepted state, at stats.t
  step_too_small,    // the next step would be below min_step (a singularity, a jump without a
                     // breakpoint) or too small to move t
  too_many_steps,    // max_steps attempts without reaching t1
  invalid_argument,  // t1 < t0, a non-finite time or interval, unsorted breakpoints, bad settings
};

/// The Butcher tableau of Cash & Karp, "A variable order Runge-Kutta method for initial value
/// problems with rapidly varying right-hand sides", ACM TOMS 16(3), 1990, 201-222, table 5:
///   c_i | a_ij                                                     b5_i       b4_i
///   0   |                                                          37/378     2825/27648
///   1/5 | 1/5                                                      0          0
///   3/10| 3/40        9/40                                         250/621    18575/48384
///   3/5 | 3/10        -9/10     6/5                                125/594    13525/55296
///   1   | -11/54      5/2       -70/27     35/27                   0          277/14336
///   7/8 | 1631/55296  175/512   575/13824  44275/110592  253/4096  512/1771   1/4
/// b5 gives the fifth-order solution (the one kept: local extrapolation); e_i = b5_i - b4_i gives
/// the embedded estimate y5 - y4 of the fourth-order solution's local error, O(h^5).
namespace cash_karp {
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 3.0 / 5, c5 = 1.0, c6 = 7.0 / 8;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 3.0 / 10, a42 = -9.0 / 10, a43 = 6.0 / 5;
constexpr double a51 = -11.0 / 54, a52 = 5.0 / 2, a53 = -70.0 / 27, a54 = 35.0 / 27;
constexpr double a61 = 1631.0 / 55296, a62 = 175.0 / 512, a63 = 575.0 / 13824, a64 = 44275.0 / 110592,
                 a65 = 253.0 / 4096;
constexpr double b1 = 37.0 / 378, b3 = 250.0 / 621, b4 = 125.0 / 594, b6 = 512.0 / 1771;
constexpr double e1 = b1 - 2825.0 / 27648, e3 = b3 - 18575.0 / 48384, e4 = b4 - 13525.0 / 55296, e5 = -277.0 / 14336,
                 e6 = b6 - 1.0 / 4;
}  // namespace cash_karp

/// One Cash-Karp step of size h from (t, y), where dydt = f(t, y) is stage 1 (the caller's, so a
/// rejected step does not recompute it): k_1 = dydt, k_i = f(t + c_i h, y + h sum_j a_ij k_j),
///   y5 = y + h sum_i b5_i k_i,   err = h sum_i e_i k_i   (= y5 - y4).
/// Stage times are clamped to t_last, the latest time the step may evaluate at (integrate() uses
/// it to keep a step that ends on a breakpoint on the breakpoint's left). Five evaluations.
/// \param[in] y, dydt The state at t and f there (dim N); t, h and t_last in the system's time unit.
/// \param[out] y5, err The fifth-order state and the error estimate y5 - y4 (dim N, y's units).
/// Returns false, leaving y5 and err unspecified, when the system returned false. Throws nothing
/// of its own; what `system` throws propagates.
template <int N, class System>
bool cash_karp_step(System&& system, double t, double h, const Vector<N>& y, const Vector<N>& dydt, Vector<N>& y5,
                    Vector<N>& err, double t_last = std::numeric_limits<double>::infinity()) {
  using namespace cash_karp;
  const auto at = [&](double c) { return std::min(t + c * h, t_last); };
  const Vector<N>& k1 = dydt;
  Vector<N> k2, k3, k4, k5, k6;
  Vector<N> yi = y + h * (a21 * k1);
  if (!system(at(c2), yi, k2)) return false;
  yi = y + h * (a31 * k1 + a32 * k2);
  if (!system(at(c3), yi, k3)) return false;
  yi = y + h * (a41 * k1 + a42 * k2 + a43 * k3);
  if (!system(at(c4), yi, k4)) return false;
  yi = y + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4);
  if (!system(at(c5), yi, k5)) return false;
  yi = y + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5);
  if (!system(at(c6), yi, k6)) return false;
  y5 = y + h * (b1 * k1 + b3 * k3 + b4 * k4 + b6 * k6);
  err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6);
  return true;
}

namespace cash_karp {

/// max_i |err_i| / (abs_tol + rel_tol max(|y_i|, |y_new_i|)), dimensionless: the step passes
/// when <= 1. Infinite when anything is not finite, so an overflow is a rejection, never a NaN in
/// y (abs_tol > 0, so the quotient itself is never 0/0).
template <int N>
double error_norm(const Vector<N>& y, const Vector<N>& y_new, const Vector<N>& err, const CashKarpSettings& s) {
  if (!y_new.allFinite() || !err.allFinite()) return std::numeric_limits<double>::infinity();
  const auto scale = s.abs_tol + s.rel_tol * y.array().abs().max(y_new.array().abs());
  return (err.array().abs() / scale).maxCoeff();
}

/// The step-size controller (Numerical Recipes' rkqs): the error of a step of size h scales as
/// h^5, so h_new = 0.9 h norm^(-1/5) after an accepted step, at most 5x (and 5x when norm = 0),
/// and h_new = 0.9 h norm^(-1/4) after a rejected one, at least a tenth of h. Both return the
/// dimensionless factor h_new / h for the error_norm() `norm`.
inline double grow_factor(double norm) { return norm > 0 ? std::min(5.0, 0.9 * std::pow(norm, -0.2)) : 5.0; }
/// See grow_factor(): the factor after a rejected step, 0.1 for a non-finite norm.
inline double shrink_factor(double norm) {
  return std::isfinite(norm) ? std::max(0.1, 0.9 * std::pow(norm, -0.25)) : 0.1;
}

/// Where a step must land: samples t0 + k interval (k >= 1; one within 1e-9 interval of t1, or
/// beyond, is t1's), breakpoints in (t0, t1), and t1. The integrator lands on them in order.
/// Times in the system's unit; interval <= 0: no samples.
class Stops {
 public:
  /// `breakpoints` (n_breakpoints of them, strictly increasing) must outlive the Stops.
  Stops(double t0, double t1, double interval, const double* breakpoints, int n_breakpoints)
      : t0_(t0), t1_(t1), interval_(interval), bp_(breakpoints), n_bp_(n_breakpoints) {
    while (bp_index_ < n_bp_ && bp_[bp_index_] <= t0_) ++bp_index_;
    starts_at_breakpoint_ = bp_index_ > 0 && bp_[bp_index_ - 1] == t0_;
  }
  /// True when t0 is itself one of the breakpoints.
  bool starts_at_breakpoint() const { return starts_at_breakpoint_; }
  /// The next time a step must land on: the earliest sample, breakpoint or t1 not yet passed.
  double next() const { return std::min({sample(), breakpoint(), t1_}); }
  /// True when next() is a breakpoint.
  bool next_is_breakpoint() const { return next() == breakpoint(); }

  /// What the end of a step was.
  struct Landing {
    bool observe;  // a sample or t1
    bool restart;  // a breakpoint
  };
  /// After each accepted step, at its end t (<= next()): moves past t, says what t was.
  Landing pass(double t) {
    const Landing landing{t == sample() || t == t1_, t == breakpoint()};
    if (t == sample()) ++sample_index_;
    if (landing.restart) ++bp_index_;
    return landing;
  }

 private:
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  double sample() const {
    if (!(interval_ > 0)) return kNever;
    // t0 + k interval, not accumulated: samples fall exactly on the grid.
    const double s = t0_ + static_cast<double>(sample_index_) * interval_;
    return s < t1_ - 1e-9 * interval_ ? s : kNever;
  }
  double breakpoint() const { return bp_index_ < n_bp_ && bp_[bp_index_] < t1_ ? bp_[bp_index_] : kNever; }

  double t0_, t1_, interval_;
  const double* bp_;
  int n_bp_;
  int bp_index_ = 0;
  long long sample_index_ = 1;  // t0, k = 0, is observed before the first step
  bool starts_at_breakpoint_ = false;
};

/// The checks behind CashKarpStatus::invalid_argument: finite t0 <= t1, a non-NaN interval,
/// strictly increasing breakpoints (non-null when n_breakpoints > 0) and usable settings.
inline bool valid_arguments(double t0, double t1, double interval, const double* breakpoints, int n_breakpoints,
                            const CashKarpSettings& s) {
  if (!std::isfinite(t0) || !std::isfinite(t1) || !(t0 <= t1) || std::isnan(interval)) return false;
  if (n_breakpoints < 0 || (n_breakpoints > 0 && breakpoints == nullptr)) return false;
  for (int i = 1; i < n_breakpoints; ++i)
    if (!(breakpoints[i - 1] < breakpoints[i])) return false;
  return s.rel_tol >= 0 && s.abs_tol > 0 && s.min_step > 0 && s.first_step >= s.min_step && s.max_step >= s.min_step;
}

/// The time at which f is evaluated at the start of a step from t: just right of a breakpoint,
/// so the system gives the new piece whether it tests t < b or t <= b.
inline double right_of(double t, bool at_breakpoint) {
  return at_breakpoint ? std::nextafter(t, std::numeric_limits<double>::infinity()) : t;
}

}  // namespace cash_karp

/// Integrates dy/dt = f(t, y) from t0 to t1 (y: the state at t0 in, at stats.t out).
///
/// system(t, y, dydt) -> bool writes f(t, y); false means it cannot be evaluated there and the
/// integration stops with system_failed. observer(t, y) or observer(t, y, dydt) is called, exactly
/// once each and in order, at t0, at every sample t0 + k sample_interval (computed so, not
/// accumulated, so it is exactly on the grid; sample_interval <= 0: no samples) and at t1 (once,
/// even when t1 is a sample, i.e. within 1e-9 sample_interval of the grid). dydt is f there: the
/// first stage of the next step, so it costs nothing, except one evaluation at t1 (made only for
/// an observer that takes dydt). A point where f fails is not observed.
///
/// Stops: no step crosses a sample, a breakpoint or t1; a step that would is clipped to land on
/// it exactly, and the step size proposed before the clip is kept for the next step (a short
/// clipped step does not shrink it). Breakpoints (strictly increasing; those outside [t0, t1) are
/// ignored) are where f may jump (ZMP schedule jumps): f is smooth between them, and the method
/// restarts at each: a step ending on b evaluates no later than the double just below b, the next
/// starts from y(b) with its stages timed from the double just above b (so the system gives the
/// right pieces whether it tests t < b or t <= b), and no stage value crosses b.
///
/// Step control: Cash-Karp 4(5) with local extrapolation (the fifth-order solution is kept), the
/// error norm of CashKarpSettings, and the controller of grow_factor/shrink_factor.
///
/// \param[in,out] y The state, dim N (fixed, N > 0).
/// \param[in] breakpoints n_breakpoints times (may be null when n_breakpoints is 0).
/// Times (t0, t1, sample_interval, breakpoints) are in the system's unit, s for BopBop's trunk.
/// Every failure is a CashKarpStatus, never an exception of its own; what `system` or `observer`
/// throws propagates.
template <int N, class System, class Observer>
CashKarpStatus integrate(System&& system, double t0, double t1, Vector<N>& y, double sample_interval,
                         const double* breakpoints, int n_breakpoints, Observer&& observer,
                         const CashKarpSettings& settings, CashKarpStats& stats) {
  static_assert(N > 0, "fixed-size states only: the hot loop must not allocate");
  using namespace cash_karp;
  constexpr bool kObserverTakesSlope = std::is_invocable_v<Observer&, double, const Vector<N>&, const Vector<N>&>;
  stats = CashKarpStats{};
  stats.t = t0;
  if (!valid_arguments(t0, t1, sample_interval, breakpoints, n_breakpoints, settings))
    return CashKarpStatus::invalid_argument;
  const auto f = [&](double t, const Vector<N>& state, Vector<N>& dydt) {
    ++stats.evaluations;
    return static_cast<bool>(system(t, state, dydt));
  };

  const auto observe = [&](double t, const Vector<N>& state, const Vector<N>& dydt) {
    if constexpr (kObserverTakesSlope)
      observer(t, state, dydt);
    else
      observer(t, state);
  };

  Stops stops(t0, t1, sample_interval, breakpoints, n_breakpoints);
  double t = t0;
  // Where the current step's stages start: t, or just above t when t is a breakpoint.
  double t_start = right_of(t0, stops.starts_at_breakpoint());
  Vector<N> dydt, y_new, err;
  if (!f(t_start, y, dydt)) return CashKarpStatus::system_failed;
  observe(t0, y, dydt);

  double h = std::min(settings.first_step, settings.max_step);  // the proposed step
  while (t < t1) {
    if (stats.accepted + stats.rejected >= settings.max_steps) return CashKarpStatus::too_many_steps;
    if (h < settings.min_step || t + h == t) return CashKarpStatus::step_too_small;
    const double stop = stops.next();
    const bool clipped = t + h >= stop;
    const double h_step = clipped ? stop - t : h;
    const double t_new = clipped ? stop : t + h;
    const double t_last = clipped && stops.next_is_breakpoint() ? std::nextafter(stop, t) : t_new;
    if (!cash_karp_step(f, t_start, h_step, y, dydt, y_new, err, t_last)) return CashKarpStatus::system_failed;

    const double norm = error_norm(y, y_new, err, settings);
    if (norm > 1) {  // rejected (norm is never NaN: see error_norm)
      ++stats.rejected;
      h = h_step * shrink_factor(norm);
      continue;
    }
    ++stats.accepted;
    const double h_next = h_step * grow_factor(norm);
    h = std::min(clipped ? std::max(h, h_next) : h_next, settings.max_step);
    t = t_new;
    y = y_new;
    stats.t = t;

    const Stops::Landing landing = stops.pass(t);
    t_start = right_of(t, landing.restart);
    if ((t < t1 || kObserverTakesSlope) && !f(t_start, y, dydt)) return CashKarpStatus::system_failed;
    if (landing.observe) observe(t, y, dydt);
  }
  return CashKarpStatus::ok;
}

/// Second-order systems (the paper's "include 2nd order differential equations"): the state is
/// y = [q; qd] (dim 2M) and accel(t, q, qd, qdd) -> bool gives qdd (dim M), so dy/dt = [qd; qdd].
/// Holds a reference to `accel`, which must outlive it.
template <int M, class Accel>
class SecondOrderSystem {
 public:
  /// Keeps `accel` by reference.
  explicit SecondOrderSystem(Accel& accel) : accel_(accel) {}
  /// dydt = [qd; qdd] at (t, y = [q; qd]); false when accel is.
  bool operator()(double t, const Vector<2 * M>& y, Vector<2 * M>& dydt) {
    const Vector<M> q = y.template head<M>();
    const Vector<M> qd = y.template tail<M>();
    Vector<M> qdd;
    if (!accel_(t, q, qd, qdd)) return false;
    dydt.template head<M>() = qd;
    dydt.template tail<M>() = qdd;
    return true;
  }

 private:
  Accel& accel_;
};

/// integrate() on [q; qd] with f from accel. observer(t, q, qd, qdd) gets, at t0, every sample
/// and t1, the state and the acceleration there: qdd is the first stage of the next step, the
/// same evaluation the integrator uses (so accelerations are saved at constant intervals for
/// one extra evaluation per call, at t1, not one per sample; at a breakpoint it is the new
/// piece's). q and qd (dim M): the state at t0 in, at stats.t out. Every failure is a CashKarpStatus; what `accel` or
/// `observer` throws propagates.
template <int M, class Accel, class Observer>
CashKarpStatus integrate_second_order(Accel&& accel, double t0, double t1, Vector<M>& q, Vector<M>& qd,
                                      double sample_interval, const double* breakpoints, int n_breakpoints,
                                      Observer&& observer, const CashKarpSettings& settings, CashKarpStats& stats) {
  SecondOrderSystem<M, std::remove_reference_t<Accel>> system(accel);
  const auto observe = [&](double t, const Vector<2 * M>& y, const Vector<2 * M>& dydt) {
    const Vector<M> q_t = y.template head<M>();
    const Vector<M> qd_t = y.template tail<M>();
    const Vector<M> qdd_t = dydt.template tail<M>();
    observer(t, q_t, qd_t, qdd_t);
  };
  Vector<2 * M> y;
  y.template head<M>() = q;
  y.template tail<M>() = qd;
  const CashKarpStatus status =
      integrate(system, t0, t1, y, sample_interval, breakpoints, n_breakpoints, observe, settings, stats);
  q = y.template head<M>();
  qd = y.template tail<M>();
  return status;
}

}  // namespace bopbop
