// The Cash-Karp 4(5) integrator (engine/cash_karp.hpp): its order with fixed steps, the adaptive
// accuracy, samples exactly on the grid, restarts at breakpoints, and how it fails.
#include "engine/cash_karp.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include "malloc_counter.hpp"

#include <cstdio>
#include <limits>
#include <vector>

namespace bopbop {
namespace {

using V1 = Vector<1>;
using V2 = Vector<2>;

constexpr double kPi = 3.14159265358979323846;

// y' = y cos t, y(0) = 1: y = exp(sin t).
double exact_exp_sin(double t) { return std::exp(std::sin(t)); }
bool exp_sin(double t, const V1& y, V1& dydt) {
  dydt(0) = y(0) * std::cos(t);
  return true;
}

// q'' = -w^2 q, q(0) = 1, q'(0) = 0: q = cos wt, q' = -w sin wt.
constexpr double kW = 2 * kPi;
bool oscillator(double, const V1& q, const V1&, V1& qdd) {
  qdd = -kW * kW * q;
  return true;
}
V2 exact_oscillator(double t) { return V2(std::cos(kW * t), -kW * std::sin(kW * t)); }

// The fifth-order solution with n fixed steps over [0, t1].
template <int N, class System>
Vector<N> fixed_steps(System&& system, Vector<N> y, double t1, int n) {
  const double h = t1 / n;
  Vector<N> dydt, y5, err;
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    EXPECT_TRUE(system(t, y, dydt));
    EXPECT_TRUE(cash_karp_step(system, t, h, y, dydt, y5, err));
    y = y5;
  }
  return y;
}

// log2 of successive error ratios, as h halves.
std::vector<double> orders(const std::vector<double>& errors) {
  std::vector<double> p;
  for (size_t i = 1; i < errors.size(); ++i) p.push_back(std::log2(errors[i - 1] / errors[i]));
  return p;
}

void expect_orders_in(const std::vector<double>& errors, double lo, double hi) {
  for (double p : orders(errors)) {
    EXPECT_GE(p, lo);
    EXPECT_LE(p, hi);
  }
}

TEST(CashKarpStep, FifthOrderSolutionConvergesAtOrderFive) {
  std::vector<double> errors;
  for (int n : {10, 20, 40, 80}) {
    const V1 y = fixed_steps(exp_sin, V1(1.0), 5.0, n);
    errors.push_back(std::abs(y(0) - exact_exp_sin(5.0)));
  }
  for (double p : orders(errors)) std::printf("  exp(sin t), global order %.3f\n", p);
  expect_orders_in(errors, 4.5, 5.6);
}

TEST(CashKarpStep, SecondOrderOscillatorConvergesAtOrderFive) {
  std::vector<double> errors, energy_drift;
  SecondOrderSystem<1, decltype(oscillator)> system(oscillator);
  for (int n : {20, 40, 80, 160}) {
    const V2 y = fixed_steps(system, V2(1.0, 0.0), 2.0, n);
    errors.push_back((y - exact_oscillator(2.0)).cwiseAbs().maxCoeff());
    const double energy = 0.5 * (y(1) * y(1) + kW * kW * y(0) * y(0));
    energy_drift.push_back(std::abs(energy - 0.5 * kW * kW));
  }
  for (double p : orders(errors)) std::printf("  oscillator, global order %.3f\n", p);
  for (double p : orders(energy_drift)) std::printf("  oscillator, energy drift order %.3f\n", p);
  expect_orders_in(errors, 4.5, 5.6);
  expect_orders_in(energy_drift, 4.5, 5.6);
}

// One step from the exact solution at t = 0.4: the embedded estimate y5 - y4 is O(h^5) and is
// the fourth-order solution's true local error to leading order.
TEST(CashKarpStep, EmbeddedEstimateIsTheFourthOrderLocalError) {
  const double t = 0.4;
  const V1 y(exact_exp_sin(t));
  V1 dydt, y5, err;
  ASSERT_TRUE(exp_sin(t, y, dydt));
  std::vector<double> estimates, y4_errors, y5_errors;
  for (double h : {0.2, 0.1, 0.05, 0.025}) {
    ASSERT_TRUE(cash_karp_step(exp_sin, t, h, y, dydt, y5, err));
    const double exact = exact_exp_sin(t + h);
    estimates.push_back(std::abs(err(0)));
    y4_errors.push_back(std::abs(exact - (y5(0) - err(0))));
    y5_errors.push_back(std::abs(exact - y5(0)));
  }
  for (double p : orders(estimates)) std::printf("  embedded estimate, local order %.3f\n", p);
  for (double p : orders(y4_errors)) std::printf("  y4 true local error, order %.3f\n", p);
  for (double p : orders(y5_errors)) std::printf("  y5 true local error, order %.3f\n", p);
  expect_orders_in(estimates, 4.5, 5.6);
  expect_orders_in(y4_errors, 4.5, 5.6);
  EXPECT_NEAR(estimates.back() / y4_errors.back(), 1.0, 0.1);
  // The kept solution is one order better locally.
  for (double p : orders(y5_errors)) EXPECT_GE(p, 5.5);
}

// The controller: h_new / h = 0.9 norm^(-1/5) after an accepted step, capped at 5; 0.9 norm^(-1/4)
// after a rejected one, at least 0.1 (and 0.1 for an overflow).
TEST(CashKarpController, GrowsAndShrinksByTheStandardFactors) {
  EXPECT_DOUBLE_EQ(cash_karp::grow_factor(1.0), 0.9);
  EXPECT_DOUBLE_EQ(cash_karp::grow_factor(1.0 / 32), 1.8);
  EXPECT_DOUBLE_EQ(cash_karp::grow_factor(1e-10), 5.0);
  EXPECT_DOUBLE_EQ(cash_karp::grow_factor(0.0), 5.0);
  EXPECT_DOUBLE_EQ(cash_karp::shrink_factor(16.0), 0.45);
  EXPECT_DOUBLE_EQ(cash_karp::shrink_factor(1e6), 0.1);
  EXPECT_DOUBLE_EQ(cash_karp::shrink_factor(std::numeric_limits<double>::infinity()), 0.1);
}

CashKarpSettings tolerance(double rel) {
  CashKarpSettings s;
  s.rel_tol = rel;
  s.abs_tol = rel * 1e-2;
  return s;
}

const auto ignore = [](double, const auto&...) {};

double adaptive_error_exp_sin(double rel_tol) {
  V1 y(1.0);
  CashKarpStats stats;
  EXPECT_EQ(integrate(exp_sin, 0.0, 10.0, y, 0.0, nullptr, 0, ignore, tolerance(rel_tol), stats), CashKarpStatus::ok);
  EXPECT_EQ(stats.t, 10.0);
  return std::abs(y(0) - exact_exp_sin(10.0));
}

double adaptive_error_oscillator(double rel_tol) {
  V1 q(1.0), qd(0.0);
  CashKarpStats stats;
  EXPECT_EQ(integrate_second_order(oscillator, 0.0, 10.0, q, qd, 0.0, nullptr, 0, ignore, tolerance(rel_tol), stats),
            CashKarpStatus::ok);
  return (V2(q(0), qd(0)) - exact_oscillator(10.0)).cwiseAbs().maxCoeff();
}

TEST(CashKarpIntegrate, MeetsTheToleranceAndTighteningHelps) {
  const double exp_sin_loose = adaptive_error_exp_sin(1e-10);
  const double exp_sin_tight = adaptive_error_exp_sin(1e-13);
  const double osc_loose = adaptive_error_oscillator(1e-10);
  const double osc_tight = adaptive_error_oscillator(1e-13);
  std::printf("  exp(sin t) on [0, 10]: %.2e at rel_tol 1e-10, %.2e at 1e-13\n", exp_sin_loose, exp_sin_tight);
  std::printf("  oscillator on [0, 10]: %.2e at rel_tol 1e-10, %.2e at 1e-13\n", osc_loose, osc_tight);
  EXPECT_LT(exp_sin_loose, 1e-8);
  EXPECT_LT(osc_loose, 1e-8);
  EXPECT_LT(exp_sin_tight, exp_sin_loose / 10);
  EXPECT_LT(osc_tight, osc_loose / 10);
}

struct Sample {
  double t, y;
};

// The sample grid of the tests below: 0.01 s, so 100 intervals on [0, 1] and 101 samples with
// both ends; 0.01 is not a binary fraction, so a grid built by adding it up would drift off k * 0.01.
constexpr double kSampleInterval = 0.01;

std::vector<Sample> sampled_exp_sin(double t0, double t1, double interval) {
  std::vector<Sample> samples;
  const auto record = [&](double t, const V1& y) { samples.push_back({t, y(0)}); };
  V1 y(exact_exp_sin(t0));
  CashKarpStats stats;
  EXPECT_EQ(integrate(exp_sin, t0, t1, y, interval, nullptr, 0, record, CashKarpSettings{}, stats), CashKarpStatus::ok);
  return samples;
}

TEST(CashKarpSamples, LandExactlyOnTheGrid) {
  const std::vector<Sample> samples = sampled_exp_sin(0.0, 1.0, kSampleInterval);
  ASSERT_EQ(samples.size(), 101u);  // k = 0..100, the last one t1
  for (size_t k = 0; k + 1 < samples.size(); ++k) {
    EXPECT_EQ(samples[k].t, 0.0 + static_cast<double>(k) * kSampleInterval) << k;
    EXPECT_NEAR(samples[k].y, exact_exp_sin(samples[k].t), 1e-8) << k;
  }
  EXPECT_EQ(samples.back().t, 1.0);
  EXPECT_NEAR(samples.back().y, exact_exp_sin(1.0), 1e-8);
}

TEST(CashKarpSamples, AnIntervalThatDoesNotDivideTheSpanEndsAtT1) {
  const std::vector<Sample> samples = sampled_exp_sin(0.0, 1.005, kSampleInterval);  // half an interval over
  ASSERT_EQ(samples.size(), 102u);                                                   // k = 0..100, then t1
  for (size_t k = 0; k + 1 < samples.size(); ++k) {
    EXPECT_EQ(samples[k].t, 0.0 + static_cast<double>(k) * kSampleInterval) << k;
    EXPECT_NEAR(samples[k].y, exact_exp_sin(samples[k].t), 1e-8) << k;
  }
  EXPECT_EQ(samples.back().t, 1.005);
  EXPECT_NEAR(samples.back().y, exact_exp_sin(1.005), 1e-8);
}

// 0.3 + 3 * 0.01 is 0.32999999999999996: that grid point is t1 = 0.33, observed once, as t1.
TEST(CashKarpSamples, AGridPointWithinRoundingOfT1IsT1) {
  const std::vector<Sample> samples = sampled_exp_sin(0.3, 0.33, kSampleInterval);
  ASSERT_EQ(samples.size(), 4u);  // 0.3, 0.31, 0.32, then t1
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(samples[k].t, 0.3 + static_cast<double>(k) * kSampleInterval);
  EXPECT_EQ(samples.back().t, 0.33);
}

// The second-order wrapper saves accelerations at the samples: the ones the integrator uses
// (the first stage of the next step), so the only extra evaluation is the one at t1.
TEST(CashKarpSamples, SecondOrderObserverGetsTheAccelerationAtTheSample) {
  int calls = 0;
  const auto accel = [&](double t, const V1& q, const V1& qd, V1& qdd) {
    ++calls;
    return oscillator(t, q, qd, qdd);
  };
  std::vector<double> times;
  const auto record = [&](double t, const V1& q, const V1& qd, const V1& qdd) {
    times.push_back(t);
    EXPECT_EQ(qdd(0), -kW * kW * q(0)) << t;
    EXPECT_NEAR(q(0), exact_oscillator(t)(0), 1e-8) << t;
    EXPECT_NEAR(qd(0), exact_oscillator(t)(1), 1e-7) << t;
  };
  V1 q(1.0), qd(0.0);
  CashKarpStats stats;
  ASSERT_EQ(
      integrate_second_order(accel, 0.0, 1.0, q, qd, kSampleInterval, nullptr, 0, record, CashKarpSettings{}, stats),
      CashKarpStatus::ok);
  ASSERT_EQ(times.size(), 101u);  // k = 0..100, the last one t1
  for (size_t k = 0; k < times.size(); ++k)
    EXPECT_EQ(times[k], k == 100 ? 1.0 : static_cast<double>(k) * kSampleInterval);
  // f at t0, five stages per attempt, f at the end of each accepted step (t1's included).
  EXPECT_EQ(stats.evaluations, 1 + 5 * (stats.accepted + stats.rejected) + stats.accepted);
  EXPECT_EQ(calls, stats.evaluations);
}

// y' = 1 before 0.3, -2 after: exact with a restart at 0.3, and no stage crosses 0.3. Both ways
// of writing the jump (t < b or t <= b) must give the same pieces, with samples (one lands a
// hair after 0.3: 3 * 0.1 > 0.3) or without.
void expect_exact_across_jump(bool jump_after_b, double sample_interval) {
  SCOPED_TRACE(jump_after_b ? "t <= b" : "t < b");
  SCOPED_TRACE(sample_interval);
  constexpr double b = 0.3;
  std::vector<double> times;
  const auto system = [&](double t, const V1&, V1& dydt) {
    times.push_back(t);
    dydt(0) = (jump_after_b ? t <= b : t < b) ? 1.0 : -2.0;
    return true;
  };
  const auto exact = [&](double t) { return t < b ? t : b - 2 * (t - b); };
  const auto check = [&](double t, const V1& y) { EXPECT_NEAR(y(0), exact(t), 1e-12) << t; };
  V1 y(0.0);
  CashKarpStats stats;
  const double breakpoints[] = {b};
  ASSERT_EQ(integrate(system, 0.0, 1.0, y, sample_interval, breakpoints, 1, check, CashKarpSettings{}, stats),
            CashKarpStatus::ok);
  EXPECT_NEAR(y(0), exact(1.0), 1e-12);
  // A piecewise-constant f has no truncation error: a rejection means a stage saw the wrong piece.
  EXPECT_EQ(stats.rejected, 0);
  // Evaluations before 0.3, then after it: a step across it, even a rejected one, would show
  // as a time beyond 0.3 followed by one before.
  size_t first_after = 0;
  while (first_after < times.size() && times[first_after] <= b) ++first_after;
  ASSERT_LT(first_after, times.size());
  for (size_t i = first_after; i < times.size(); ++i) EXPECT_GT(times[i], b) << i;
}

TEST(CashKarpBreakpoints, RestartAtAJumpIsExactAndNoStepCrossesIt) {
  for (bool jump_after_b : {false, true})
    for (double sample_interval : {0.0, 0.1}) expect_exact_across_jump(jump_after_b, sample_interval);
}

// y' = 1 has no truncation error, so the controller alone sets the step: max_step (0.05) from
// the start. A stop at 0.0501 clips the second step to a 1e-4 sliver; the step after it must be
// the 0.05 the controller proposed, not 5x the sliver: 0 -> 0.05 -> 0.0501 -> 0.1, three steps
// (regrowing from the sliver would take six).
int accepted_steps_with_a_stop_at(double stop, bool as_breakpoint) {
  const auto system = [](double, const V1&, V1& dydt) {
    dydt(0) = 1.0;
    return true;
  };
  CashKarpSettings settings;
  settings.first_step = settings.max_step = 0.05;
  V1 y(0.0);
  CashKarpStats stats;
  const double breakpoints[] = {stop};
  EXPECT_EQ(integrate(system, 0.0, 0.1, y, as_breakpoint ? 0.0 : stop, breakpoints, as_breakpoint ? 1 : 0, ignore,
                      settings, stats),
            CashKarpStatus::ok);
  EXPECT_NEAR(y(0), 0.1, 1e-15);
  return stats.accepted;
}

TEST(CashKarpStops, AClippedStepDoesNotShrinkTheNextStep) {
  EXPECT_EQ(accepted_steps_with_a_stop_at(0.0501, false), 3);  // a sample
  EXPECT_EQ(accepted_steps_with_a_stop_at(0.0501, true), 3);   // a breakpoint
}

TEST(CashKarpFailure, SystemFailureStopsAtTheLastGoodState) {
  const auto system = [](double t, const V1& y, V1& dydt) { return t <= 0.5 && exp_sin(t, y, dydt); };
  double last_observed = -1;
  const auto record = [&](double t, const V1&) { last_observed = t; };
  V1 y(1.0);
  CashKarpStats stats;
  EXPECT_EQ(integrate(system, 0.0, 1.0, y, 0.01, nullptr, 0, record, CashKarpSettings{}, stats),
            CashKarpStatus::system_failed);
  EXPECT_LE(stats.t, 0.5);
  EXPECT_GT(stats.t, 0.5 - CashKarpSettings{}.max_step);
  EXPECT_GE(stats.t, last_observed);
  EXPECT_GT(last_observed, 0.4);
  EXPECT_NEAR(y(0), exact_exp_sin(stats.t), 1e-9);
}

TEST(CashKarpFailure, AFailureAtT0IsReportedAtT0) {
  const auto system = [](double, const V1&, V1&) { return false; };
  int observed = 0;
  const auto record = [&](double, const V1&) { ++observed; };
  V1 y(1.0);
  CashKarpStats stats;
  EXPECT_EQ(integrate(system, 0.25, 1.0, y, 0.01, nullptr, 0, record, CashKarpSettings{}, stats),
            CashKarpStatus::system_failed);
  EXPECT_EQ(stats.t, 0.25);
  EXPECT_EQ(stats.evaluations, 1);
  EXPECT_EQ(observed, 0);
  EXPECT_EQ(y(0), 1.0);
}

TEST(CashKarpFailure, BlowUpStopsWithoutNaN) {
  // y' = y^2, y(0) = 1: y = 1 / (1 - t), infinite at t = 1.
  const auto system = [](double, const V1& y, V1& dydt) {
    dydt = y.cwiseProduct(y);
    return true;
  };
  V1 y(1.0);
  CashKarpStats stats;
  const CashKarpStatus status = integrate(system, 0.0, 2.0, y, 0.0, nullptr, 0, ignore, CashKarpSettings{}, stats);
  std::printf("  blow-up: status %d at t = %.15f, y = %.3e\n", static_cast<int>(status), stats.t, y(0));
  EXPECT_TRUE(status == CashKarpStatus::step_too_small || status == CashKarpStatus::too_many_steps);
  // It follows the blow-up to where its own solution (accurate to ~1e-10) is singular.
  EXPECT_NEAR(stats.t, 1.0, 1e-6);
  EXPECT_TRUE(std::isfinite(y(0)));
  EXPECT_GT(y(0), 1e9);
  // With a coarser min_step it gives up earlier, still on the solution.
  CashKarpSettings coarse;
  coarse.min_step = 1e-8;
  y = V1(1.0);
  EXPECT_EQ(integrate(system, 0.0, 2.0, y, 0.0, nullptr, 0, ignore, coarse, stats), CashKarpStatus::step_too_small);
  std::printf("  blow-up, min_step 1e-8: stops at 1 - t = %.2e\n", 1 - stats.t);
  EXPECT_LT(stats.t, 1 - 1e-8);
  EXPECT_NEAR(y(0) * (1 - stats.t), 1.0, 1e-3);  // its singularity is ~1e-10 late
}

TEST(CashKarpFailure, StiffProblemRunsOutOfSteps) {
  // y' = -1e6 (y - cos t): stable only for h below ~3e-6 with an explicit method.
  const auto system = [](double t, const V1& y, V1& dydt) {
    dydt(0) = -1e6 * (y(0) - std::cos(t));
    return true;
  };
  CashKarpSettings settings;
  settings.max_steps = 20000;  // far fewer than the 3e6 steps of 3e-6 s that [0, 10] would take
  V1 y(1.0);
  CashKarpStats stats;
  EXPECT_EQ(integrate(system, 0.0, 10.0, y, 0.0, nullptr, 0, ignore, settings, stats), CashKarpStatus::too_many_steps);
  EXPECT_EQ(stats.accepted + stats.rejected, settings.max_steps);
  EXPECT_TRUE(std::isfinite(y(0)));
  EXPECT_NEAR(y(0), std::cos(stats.t), 1e-5);
}

TEST(CashKarpFailure, InvalidArgumentsAreRefused) {
  V1 y(1.0);
  CashKarpStats stats;
  EXPECT_EQ(integrate(exp_sin, 1.0, 0.0, y, 0.0, nullptr, 0, ignore, CashKarpSettings{}, stats),
            CashKarpStatus::invalid_argument);
  const double unsorted[] = {0.6, 0.4};
  EXPECT_EQ(integrate(exp_sin, 0.0, 1.0, y, 0.0, unsorted, 2, ignore, CashKarpSettings{}, stats),
            CashKarpStatus::invalid_argument);
  EXPECT_EQ(y(0), 1.0);
  EXPECT_EQ(stats.evaluations, 0);
}

// A 10-dof second-order system (the size of BopBop's tree) with samples and breakpoints: no
// allocation anywhere in the integration. It spans one reference step, 0.75 s, sampled every
// 0.01 s (75 samples after t0), and its forcing jumps at a breakpoint, 0.2 s.
TEST(CashKarpAllocation, IntegrateDoesNotAllocate) {
  using V10 = Vector<10>;
  constexpr double kStep = 0.75, kJump = 0.2;  // s
  const auto accel = [](double t, const V10& q, const V10& qd, V10& qdd) {
    qdd = -q - 0.1 * qd + V10::Constant(t < kJump ? 0.0 : 1.0);
    return true;
  };
  double last_t = 0, sum = 0;
  const auto observe = [&](double t, const V10& q, const V10&, const V10& qdd) {
    last_t = t;
    sum += q.sum() + qdd.sum();
  };
  if (!test::kCanCountMallocs) GTEST_SKIP() << "malloc cannot be counted here";
  V10 q = V10::LinSpaced(0.0, 1.0), qd = V10::Zero();
  const double breakpoints[] = {kJump};
  CashKarpStats stats;
  const long before = test::malloc_count();
  const CashKarpStatus status = integrate_second_order(accel, 0.0, kStep, q, qd, kSampleInterval, breakpoints, 1,
                                                       observe, CashKarpSettings{}, stats);
  const long allocations = test::malloc_count() - before;
  ASSERT_EQ(status, CashKarpStatus::ok);
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(last_t, kStep);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GT(stats.accepted, 75);  // steps stop at every sample: at least one per sample interval
}

}  // namespace
}  // namespace bopbop
