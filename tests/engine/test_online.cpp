// The online stage (engine/motion_coordinator.hpp, forward_dynamics.hpp): forward dynamics against the
// independent Newton-Euler pass and against energy conservation, the open loop against the solved
// step and the physics of its divergence, the tracking feedback over many steps, pushes, step
// boundaries and gait changes.
#include "engine/dynamics.hpp"
#include "engine/motion_coordinator.hpp"
#include "engine/offline_stage.hpp"
#include "malloc_counter.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>

using namespace bopbop;

namespace {

using test_support::model;
using test_support::robot;

constexpr double kMotionRate = 1000.0;  // Hz: OnlineSettings' default, 1 ms per motion cycle
constexpr double kFineRate = 5000.0;    // Hz: the largest sample rate solve_gait offers (SolveOptions::kRate)

std::shared_ptr<const Solution> solved(double rate, const GaitParameters& gait = {}) {
  SolveOptions options;
  options.rate = rate;
  return std::make_shared<const Solution>(solve_gait(model(), robot().human, gait, options));
}
// The reference gait sampled at the motion rate (what `bopbop walk` and the tests walk).
const std::shared_ptr<const Solution>& reference_gait() {
  static const auto g = solved(kMotionRate);
  return g;
}

const FlatGround kGround;

VecN random_tree_vector(std::mt19937& rng, double scale, double floor_scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  VecN v;
  for (int i = 0; i < kDof; ++i) v[i] = scale * u(rng);
  v[floor_roll] = floor_scale * u(rng);
  v[floor_pitch] = floor_scale * u(rng);
  return v;
}

double max_abs(const VecA& v) { return v.cwiseAbs().maxCoeff(); }

// Largest change of any link's world pose (position in m, rotation-matrix entries) between two sets.
double pose_difference(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  double d = 0.0;
  for (std::size_t l = 0; l < a.size(); ++l) d = std::max(d, (a[l].matrix() - b[l].matrix()).cwiseAbs().maxCoeff());
  return d;
}

OnlineSettings open_loop(double rate) {
  OnlineSettings s;
  s.rate = rate;
  s.control = Control::open_loop;
  return s;
}

// Largest |q - q_solved| over the cycles up to `until` (s), the motion rate a multiple of the
// solution's sample rate so that every cycle ends on a sample.
double open_loop_error(const std::shared_ptr<const Solution>& gait, double motion_rate, double until) {
  MotionCoordinator m(model(), kGround, gait, open_loop(motion_rate));
  const Samples& x = gait->samples;
  const double sample_rate = 1.0 / (x.t[1] - x.t[0]);
  const long per_sample = std::lround(motion_rate / sample_rate);
  double worst = 0.0;
  for (long k = 1; k <= std::lround(until * motion_rate); ++k) {
    m.cycle();
    if (k % per_sample) continue;
    worst = std::max(worst, max_abs(m.q() - to_vec(x.q[static_cast<std::size_t>(k / per_sample)])));
  }
  return worst;
}

// The open-loop system's linearisation about the solved state of sample k: x = [q; q̇],
// ẋ = A x with the torques held at the solved ones; its largest real eigenvalue (1/s).
double unstable_rate(const Solution& gait, std::size_t k) {
  const SupportTree& tree = model().support_tree(Side::right);
  const Samples& x = gait.samples;
  const auto qdd = [&](const VecA& qa, const VecA& qda) {
    VecN q = VecN::Zero(), qd = VecN::Zero(), out;
    for (int j = 0; j < kActuated; ++j) {
      q[tree.dof_of[j]] = qa[j];
      qd[tree.dof_of[j]] = qda[j];
    }
    ForwardDynamicsData d;
    EXPECT_TRUE(forward_dynamics(tree, q, qd, to_vec(x.torque[k]), ExternalForce{}, out, d));
    return VecA(actuated(tree, out));
  };
  const VecA q = to_vec(x.q[k]), qd = to_vec(x.qd[k]), a0 = qdd(q, qd);
  Eigen::Matrix<double, 16, 16> A = Eigen::Matrix<double, 16, 16>::Zero();
  A.topRightCorner<8, 8>().setIdentity();
  const double eps = 1e-7;
  for (int j = 0; j < kActuated; ++j) {
    VecA dq = q, dv = qd;
    dq[j] += eps;
    dv[j] += eps;
    A.block<8, 1>(8, j) = (qdd(dq, qd) - a0) / eps;
    A.block<8, 1>(8, 8 + j) = (qdd(q, dv) - a0) / eps;
  }
  return Eigen::EigenSolver<decltype(A)>(A).eigenvalues().real().maxCoeff();
}

}  // namespace

// ---- forward dynamics ---------------------------------------------------------------------------

class BothSupports : public ::testing::TestWithParam<Side> {};

TEST_P(BothSupports, ForwardDynamicsInvertsNewtonEuler) {
  // q̈ from H q̈ = P - h, fed back to the independent RNEA, gives back P on the actuated joints,
  // and the floor wrench the RNEA finds; with held pseudo-joints at non-zero angles too.
  const SupportTree& tree = model().support_tree(GetParam());
  std::mt19937 rng(17);
  ForwardDynamicsData d;
  NewtonEulerData ne;
  for (int trial = 0; trial < 50; ++trial) {
    VecN q = random_tree_vector(rng, 1.0, 0.05), qd = random_tree_vector(rng, 3.0, 0.0), qdd;
    VecA P;
    for (int j = 0; j < kActuated; ++j) P[j] = 20.0 * std::sin(1.3 * j + trial);
    ASSERT_TRUE(forward_dynamics(tree, q, qd, P, ExternalForce{}, qdd, d));
    EXPECT_EQ(qdd[floor_roll], 0.0);
    EXPECT_EQ(qdd[floor_pitch], 0.0);
    const VecN tau = inverse_dynamics(tree, q, qd, qdd, ne);
    EXPECT_LT(max_abs(actuated(tree, tau) - P), 1e-9) << "trial " << trial;
    EXPECT_LT((ne.floor_wrench - d.floor_wrench).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    // The pseudo-joint rows: the floor's moment about each held axis through the sole centre.
    EXPECT_NEAR(tau[floor_roll], d.floor_wrench[0], 1e-9);
  }
}

TEST_P(BothSupports, CompositeMassMatrixAndBiasEqualThePapers) {
  const SupportTree& tree = model().support_tree(GetParam());
  std::mt19937 rng(23);
  ForwardDynamicsData d;
  PaperDynamics paper;
  for (int trial = 0; trial < 30; ++trial) {
    const VecN q = random_tree_vector(rng, 1.0, 0.05), qd = random_tree_vector(rng, 3.0, 0.0);
    ASSERT_TRUE(held_foot_dynamics(tree, q, qd, ExternalForce{}, d));
    paper_dynamics(tree, q, qd, paper);
    for (int a = 0; a < kActuated; ++a)
      for (int b = 0; b < kActuated; ++b) EXPECT_NEAR(d.H_aa(a, b), paper.H(tree.dof_of[a], tree.dof_of[b]), 1e-10);
    EXPECT_LT((d.h - paper.h).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((d.L * d.L.transpose() - d.H_aa).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST_P(BothSupports, APushEntersAsItsGeneralisedForce) {
  // H q̈ = P + J^T f - h: the RNEA (which knows no push) must need P + J^T f, with
  // (J^T f)_k = e_k . ((C - Z_k) x f) for every joint k that carries the trunk.
  const SupportTree& tree = model().support_tree(GetParam());
  const int trunk = tree.dof_of[waist_roll];
  std::mt19937 rng(29);
  ForwardDynamicsData d;
  NewtonEulerData ne;
  TreeKinematics kin;
  const auto carried = ancestor_masks(tree);
  for (int trial = 0; trial < 20; ++trial) {
    const VecN q = random_tree_vector(rng, 0.8, 0.0), qd = random_tree_vector(rng, 2.0, 0.0);
    const Vec3 f(40.0 * std::cos(trial), 30.0 * std::sin(trial), 10.0);
    VecN qdd;
    ASSERT_TRUE(forward_dynamics(tree, q, qd, VecA::Zero(), ExternalForce{trunk, f}, qdd, d));
    const VecN tau = inverse_dynamics(tree, q, qd, qdd, ne);
    link_frames(tree, q, kin);
    VecN JtF = VecN::Zero();
    for (int k = 0; k < kDof; ++k)
      if (carried[trunk] & (1u << k))
        JtF[k] = kin.link[k].axis.dot((kin.link[trunk].com - kin.link[k].origin).cross(f));
    EXPECT_LT(max_abs(actuated(tree, tau - JtF)), 1e-9) << "trial " << trial;
    // The floor supplies what the push does not.
    EXPECT_LT((ne.floor_wrench.tail<3>() - f - d.floor_wrench.tail<3>()).norm(), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Support, BothSupports, ::testing::Values(Side::right, Side::left),
                         [](const auto& p) { return std::string(side_name(p.param)); });

TEST(ForwardDynamics, PassiveMotionConservesEnergy) {
  // No torques, foot held: kinetic plus potential energy, T = q̇^T H q̇ / 2 and V = M g z_com,
  // is constant (integrated here with RK4 at 0.1 ms over 0.3 s of a collapsing robot).
  const SupportTree& tree = model().support_tree(Side::right);
  VecN q = VecN::Zero(), qd = VecN::Zero();
  const auto& x = reference_gait()->samples;
  for (int j = 0; j < kActuated; ++j) {
    q[tree.dof_of[j]] = x.q[0][j];
    qd[tree.dof_of[j]] = x.qd[0][j];
  }
  ForwardDynamicsData d;
  const auto energy = [&](const VecN& qq, const VecN& vv) {
    VecN a;
    EXPECT_TRUE(forward_dynamics(tree, qq, vv, VecA::Zero(), ExternalForce{}, a, d));
    const VecA v = actuated(tree, vv);
    double z = 0.0;
    for (int j = 0; j < kDof; ++j) z += tree.body[j].inertia.mass * d.kin.link[j].com.z();
    return 0.5 * v.dot(d.H_aa * v) + kGravity * z;
  };
  const auto accel = [&](const VecN& qq, const VecN& vv) {
    VecN a;
    EXPECT_TRUE(forward_dynamics(tree, qq, vv, VecA::Zero(), ExternalForce{}, a, d));
    return a;
  };
  const double E0 = energy(q, qd), h = 1e-4;
  double worst = 0.0, kinetic_seen = 0.0;
  constexpr int kSteps = 3000;  // 0.3 s at h
  for (int k = 0; k < kSteps; ++k) {
    const VecN a1 = accel(q, qd), v2 = qd + 0.5 * h * a1, a2 = accel(q + 0.5 * h * qd, v2);
    const VecN v3 = qd + 0.5 * h * a2, a3 = accel(q + 0.5 * h * v2, v3);
    const VecN v4 = qd + h * a3, a4 = accel(q + h * v3, v4);
    q += h / 6.0 * (qd + 2.0 * v2 + 2.0 * v3 + v4);
    qd += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    worst = std::max(worst, std::abs(energy(q, qd) - E0));
    kinetic_seen = std::max(kinetic_seen, 0.5 * actuated(tree, qd).dot(d.H_aa * actuated(tree, qd)));
  }
  EXPECT_GT(kinetic_seen, 10.0);  // it really moved (J)
  EXPECT_LT(worst, 1e-6 * kinetic_seen);
}

// ---- nominal ------------------------------------------------------------------------------------

TEST(Nominal, InterpolatesTheSolvedStepPieceByPiece) {
  // A 1 kHz solution interpolated at the 5 kHz samples of the same gait, on the right segment
  // (one-sided at the breakpoints, where the torques jump).
  const auto fine = solved(kFineRate);
  const Nominal nominal(reference_gait());
  const Samples& x = fine->samples;
  double worst_q = 0.0, worst_P = 0.0, jump = 0.0;
  NominalPoint p;
  for (std::size_t k = 0; k < x.size(); ++k) {
    int segment = 0;
    while (segment + 1 < nominal.segments() && !(x.t[k] < nominal.segment_end(segment))) ++segment;
    nominal.at(x.t[k], segment, Side::right, p);
    worst_q = std::max(worst_q, max_abs(p.q - to_vec(x.q[k])));
    worst_P = std::max(worst_P, max_abs(p.torque - to_vec(x.torque[k])));
  }
  for (int i = 0; i + 1 < nominal.segments(); ++i) {
    NominalPoint left, right;
    nominal.at(nominal.segment_end(i), i, Side::right, left);
    nominal.at(nominal.segment_end(i), i + 1, Side::right, right);
    EXPECT_LT(max_abs(left.q - right.q), 2e-8);  // q is C1 across a breakpoint: both sides extrapolate to it
    jump = std::max(jump, max_abs(left.torque - right.torque));
  }
  EXPECT_LT(worst_q, 1e-7);  // rad: O(dt^4) at dt = 1 ms
  EXPECT_LT(worst_P, 1e-4);  // N m, of torques up to tens of N m
  EXPECT_GT(jump, 0.1);      // the jumps are real, and kept
}

TEST(Nominal, TheLeftStepIsTheRightOneMirrored) {
  const Nominal nominal(reference_gait());
  NominalPoint r, l;
  // 0.3 s lies in the schedule's second segment (index 1), from 0.20 T = 0.15 s to 0.75 T = 0.5625 s.
  nominal.at(0.3, 1, Side::right, r);
  nominal.at(0.3, 1, Side::left, l);
  EXPECT_EQ(l.q[left_knee_pitch], r.q[right_knee_pitch]);
  EXPECT_EQ(l.q[right_hip_pitch], r.q[left_hip_pitch]);
  EXPECT_EQ(l.q[waist_pitch], r.q[waist_pitch]);
  EXPECT_EQ(l.q[waist_roll], -r.q[waist_roll]);
  EXPECT_EQ(l.torque[waist_roll], -r.torque[waist_roll]);
}

TEST(Nominal, RefusesWhatCannotBeWalked) {
  Solution left = *reference_gait();
  left.support = Side::left;
  EXPECT_THROW(Nominal(std::make_shared<const Solution>(left)), ParameterError);
  Solution empty = *reference_gait();
  empty.samples = Samples{};
  EXPECT_THROW(Nominal(std::make_shared<const Solution>(empty)), ParameterError);
  EXPECT_THROW(Nominal(nullptr), ParameterError);
}

// ---- open loop ----------------------------------------------------------------------------------

TEST(OpenLoop, ReproducesTheSolvedStepUntilItsInstabilityTakesOver) {
  // The solved torques alone, from the solved initial state. BopBop driven by torques alone is
  // unstable (next test), so a numerical error of 1e-12 grows ~1e9 times over a step: the bound
  // of 1e-4 rad holds over the first 0.4 s at the default rates (1 kHz solution and motion),
  // and over 0.55 s with both at 5 kHz.
  EXPECT_LT(open_loop_error(reference_gait(), kMotionRate, 0.40), 1e-4);
  const auto fine = solved(kFineRate);
  EXPECT_LT(open_loop_error(fine, kFineRate, 0.55), 1e-4);
  // The numerics converge: finer sampling and integration shrink the error at a fixed time.
  EXPECT_LT(open_loop_error(fine, kFineRate, 0.45), 0.01 * open_loop_error(reference_gait(), kMotionRate, 0.45));
}

TEST(OpenLoop, DivergesAtTheRateOfTheUnstableModeOfThePhysics) {
  // The open-loop error grows like exp(lambda t), lambda the largest real eigenvalue of the
  // torque-driven dynamics linearised about the solved step (the pelvis pitching under the
  // trunk's weight): the divergence is the physics, not the integration.
  // From 0.35 s, where the error is well above rounding, to 0.55 s, where it is still small (about
  // 1e-3 rad, the table in docs/online.md "Open loop") and grows as exp(lambda t).
  const auto& gait = *reference_gait();
  const double e1 = open_loop_error(reference_gait(), kMotionRate, 0.35);
  const double e2 = open_loop_error(reference_gait(), kMotionRate, 0.55);
  const double growth = std::log(e2 / e1) / 0.20;  // 1/s, over the 0.20 s between them
  double lambda = 0.0;  // its mean over the same span: the samples (1 kHz) at 0.35, 0.40, ..., 0.55 s
  for (std::size_t k : {350u, 400u, 450u, 500u, 550u}) lambda += unstable_rate(gait, k) / 5.0;
  EXPECT_GT(lambda, 20.0);  // 1/s: a time constant of tens of milliseconds
  EXPECT_NEAR(growth, lambda, 0.25 * lambda);
  // Over the whole step the amplification exp(integral of lambda) exceeds 1e9: no double-
  // precision replay of the step can stay within 1e-4 rad of it to the end.
  double exponent = 0.0;  // by the rectangle rule over every 25th sample: 25 ms at 1 kHz
  for (std::size_t k = 0; k + 25 < gait.samples.size(); k += 25) exponent += unstable_rate(gait, k) * 0.025;
  EXPECT_GT(exponent, std::log(1e9));
}

TEST(OpenLoop, AMotionCycleAllocatesNothing) {
  if (!test::kCanCountMallocs) GTEST_SKIP() << "no malloc counting under this allocator";
  MotionCoordinator m(model(), kGround, reference_gait());
  for (int k = 0; k < 10; ++k) m.cycle();  // past the first cycles' one-off work
  const long before = test::malloc_count();
  for (int k = 0; k < 3000; ++k) m.cycle();  // 3 s at 1 kHz, four steps: boundaries and breakpoints included
  EXPECT_EQ(test::malloc_count(), before);
  EXPECT_EQ(m.step(), 4);
}

// ---- tracking feedback --------------------------------------------------------------------------

// Each closed loop adds nothing to the solved torques on the solved step: the tracking feedback
// exactly nothing (e = ė = 0), the balance controller (P = H_aa q̈ + h_a from the composite
// bodies) the rounding by which its H and h differ from the Newton-Euler torques of the solve.
class Feedback : public ::testing::TestWithParam<Control> {};
INSTANTIATE_TEST_SUITE_P(Controls, Feedback, ::testing::Values(Control::tracking, Control::balance),
                         [](const auto& info) { return info.param == Control::tracking ? "tracking" : "balance"; });

TEST_P(Feedback, IsZeroOnTheNominalAndSmallNearIt) {
  OnlineSettings settings;
  settings.control = GetParam();
  MotionCoordinator m(model(), kGround, reference_gait(), settings);
  constexpr double kRounding = 1e-10;  // N m: composite-body H, h against Newton-Euler (ForwardDynamics tests)
  EXPECT_LE(max_abs(m.feedback()), GetParam() == Control::tracking ? 0.0 : kRounding);
  EXPECT_GT(max_abs(m.torque()), 1.0);
  double worst = 0.0;
  constexpr int kOneStep = 750;  // motion cycles: the reference step's 0.75 s at 1 kHz
  for (int k = 0; k < kOneStep; ++k) {
    m.cycle();
    worst = std::max(worst, max_abs(m.feedback()));
  }
  EXPECT_LT(worst, 1e-3);  // N m: the feed-forward does the walking
  // Off the nominal it acts: a push gives a correction of newton-metres.
  m.push(Vec3(10.0, 0.0, 0.0), 0.1);       // N, s: one the walk recovers from (Push, below)
  for (int k = 0; k < 50; ++k) m.cycle();  // 50 ms into it
  EXPECT_GT(max_abs(m.feedback()), 0.5);
}

TEST_P(Feedback, KeepsTheWalkOnTheGaitOverAHundredSteps) {
  OnlineSettings settings;
  settings.control = GetParam();
  MotionCoordinator m(model(), kGround, reference_gait(), settings);
  const GaitParameters& gait = reference_gait()->gait;
  const Samples& x = reference_gait()->samples;
  double worst = 0.0, zmp_off = 0.0;
  constexpr int kSteps = 110;  // over a hundred, as the test's name says
  while (m.step() < kSteps && !m.fallen()) {
    m.cycle();
    worst = std::max(worst, max_abs(m.q() - m.reference().q));
    // The ZMP of the simulated motion against the solved step's (y mirrored on the left foot),
    // away from the schedule's jumps, where the two may sit on either side of one.
    const double t = m.step_time();
    bool at_jump = false;
    for (const ZmpSegment& s : gait.zmp_schedule) at_jump = at_jump || std::abs(t - s.until * gait.step_period) < 1e-6;
    if (at_jump) continue;
    const auto& solved_zmp = x.zmp[static_cast<std::size_t>(std::lround(t * kMotionRate))];  // samples at 1 kHz
    const Vec2 expected(solved_zmp[0], lateral_sign(m.support()) * solved_zmp[1]);
    zmp_off = std::max(zmp_off, (m.zmp() - expected).norm());
  }
  ASSERT_FALSE(m.fallen()) << m.reason();
  EXPECT_LT(worst, 1e-6);    // rad
  EXPECT_LT(zmp_off, 1e-5);  // m
  // 110 steps of L forward, alternating feet, still on the ground.
  EXPECT_NEAR(m.support_origin().x(), kSteps * gait.step_length, 1e-5);
  EXPECT_NEAR(m.support_origin().y(), 0.0, 1e-9);
  EXPECT_NEAR(m.support_origin().z(), 0.0, 1e-6);
}

// ---- pushes -------------------------------------------------------------------------------------

struct PushOutcome {
  bool fallen = false;
  std::string reason;
  double worst = 0.0, after = 0.0;  // rad: largest tracking error, and after three more steps
};
PushOutcome push_at_one_second(const Vec3& force, double duration) {
  MotionCoordinator m(model(), kGround, reference_gait());
  while (m.time() < 1.0 - 1e-9) m.cycle();  // mid-way through the second step (left support)
  m.push(force, duration);
  PushOutcome out;
  while (m.step() < 5 && !m.fallen()) {
    m.cycle();
    out.worst = std::max(out.worst, max_abs(m.q() - m.reference().q));
    if (m.step() == 4) out.after = std::max(out.after, max_abs(m.q() - m.reference().q));
  }
  out.fallen = m.fallen();
  out.reason = m.reason();
  return out;
}

// Pushes for 0.1 s at mid-step are recovered up to 20 N forward or 10 N sideways and tip the robot
// from 40 N forward or 20 N sideways (docs/online.md "Pushes and tipping"): the tests stay on
// either side of those.
TEST(Push, ASmallPushOnTheTrunkIsRecovered) {
  for (const Vec3& f : {Vec3(10.0, 0.0, 0.0), Vec3(-10.0, 0.0, 0.0), Vec3(0.0, 5.0, 0.0)}) {  // N
    const PushOutcome o = push_at_one_second(f, 0.1);
    ASSERT_FALSE(o.fallen) << f.transpose() << ": " << o.reason;
    EXPECT_GT(o.worst, 1e-4) << f.transpose();  // it was pushed off the gait
    EXPECT_LT(o.after, 1e-6) << f.transpose();  // and is back on it
  }
}

// Impulses well past the largest the balance controller recovers from at any phase (3 N s
// sideways, 8 N s fore-aft: docs/online.md, "Balance"): forward, and to the robot's right while
// it stands on its left foot, for 0.3 s.
TEST(Push, ALargePushTipsItAndTheWalkStops) {
  for (const auto& [force, direction] : {std::pair{Vec3(60.0, 0.0, 0.0), "forwards"},          // N: 18 N s
                                         std::pair{Vec3(0.0, -40.0, 0.0), "to its right"}}) {  // N: 12 N s
    MotionCoordinator m(model(), kGround, reference_gait());
    while (m.time() < 1.0 - 1e-9) m.cycle();  // as push_at_one_second
    m.push(force, 0.3);
    while (!m.fallen() && m.time() < 2.0) m.cycle();
    ASSERT_TRUE(m.fallen()) << force.transpose();
    ASSERT_TRUE(m.fall().has_value());
    EXPECT_EQ(m.fall()->direction, direction) << m.reason();  // the way it was pushed
    EXPECT_EQ(m.fall()->foot, Side::left);
    EXPECT_NE(m.reason().find(std::string("BopBop fell ") + direction), std::string::npos) << m.reason();
    // Then it is seen falling, rigid: the joints keep their angles, no step is taken, and once it
    // lies still the time stops.
    const VecA q = m.q();
    const long step = m.step();
    while (m.walk_state() == WalkState::falling && m.time() < 10.0) m.cycle();
    EXPECT_EQ(m.walk_state(), WalkState::fallen);
    EXPECT_EQ(max_abs(m.q() - q), 0.0);
    EXPECT_EQ(m.step(), step);
    const double t = m.time();
    for (int k = 0; k < 100; ++k) m.cycle();
    EXPECT_EQ(m.time(), t);
  }
}

// ---- step boundaries ----------------------------------------------------------------------------

TEST(Boundaries, EveryLinkStaysPutWhenTheSupportChangesFeet) {
  MotionCoordinator m(model(), kGround, reference_gait());
  std::vector<Pose> previous, now;
  m.world_poses(previous);
  double step_max = 0.0, boundary_max = 0.0;
  Vec3 last_origin = m.support_origin();
  long boundaries = 0;
  while (m.step() < 6 && !m.fallen()) {  // six boundaries, each foot landing three times
    const long step = m.step();
    m.cycle();
    m.world_poses(now);
    const double moved = pose_difference(previous, now);
    if (m.step() != step) {
      ++boundaries;
      const Boundary& b = m.last_boundary();
      EXPECT_LT(pose_difference(b.before, b.after), 1e-12) << "boundary " << b.time;
      boundary_max = std::max(boundary_max, moved);
      // The new support foot is the one that landed, L ahead, on the other side, flat.
      EXPECT_NEAR(m.support_origin().x() - last_origin.x(), reference_gait()->gait.step_length, 1e-6);
      EXPECT_NEAR(std::abs(m.support_origin().y() - last_origin.y()), model().leg.hip_width, 1e-6);
      EXPECT_LT(m.floor_angles().cwiseAbs().maxCoeff(), 1e-6);
      EXPECT_EQ(m.support(), step % 2 ? Side::right : Side::left);
      last_origin = m.support_origin();
    } else {
      step_max = std::max(step_max, moved);
    }
    previous = now;
  }
  ASSERT_FALSE(m.fallen()) << m.reason();
  EXPECT_EQ(boundaries, 6);
  // Seen from outside, a boundary cycle moves no link more than the motion does in any other.
  EXPECT_LE(boundary_max, step_max);
}

TEST(Boundaries, ANewGaitIsTakenAtTheBoundaryWithoutAJump) {
  GaitParameters slower;  // another period and another length than the reference 0.75 s, 0.204 m
  slower.step_period = 0.8;
  slower.step_length = 0.18;
  const auto next = solved(kMotionRate, slower);
  MotionCoordinator m(model(), kGround, reference_gait());
  while (m.step() < 3 && !m.fallen()) m.cycle();  // into step 3; the new gait from the boundary into step 4
  ASSERT_FALSE(m.fallen()) << m.reason();
  m.set_gait({next});
  EXPECT_EQ(m.gait(), reference_gait());  // pending until the next boundary
  EXPECT_EQ(m.next_gait(), next);
  std::vector<Pose> previous, now;
  m.world_poses(previous);
  double step_max = 0.0, boundary_moved = 0.0, reference_jump = 0.0;
  VecA reference = m.reference().q;
  const double origin_before = m.support_origin().x();
  while (m.step() < 4 && !m.fallen()) {
    m.cycle();
    m.world_poses(now);
    if (m.step() == 4) {  // the cycle that crossed the boundary
      boundary_moved = pose_difference(previous, now);
      reference_jump = max_abs(m.reference().q - reference);
    } else {
      step_max = std::max(step_max, pose_difference(previous, now));
    }
    previous = now;
    reference = m.reference().q;
  }
  EXPECT_EQ(m.gait(), next);
  EXPECT_EQ(m.next_gait(), nullptr);
  EXPECT_LT(pose_difference(m.last_boundary().before, m.last_boundary().after), 1e-12);
  EXPECT_LE(boundary_moved, step_max);
  // rad: the reference starts where the old one ended; one cycle moves it by its rate times 1 ms.
  EXPECT_LT(reference_jump, 0.01);
  // The blend step (4) lands the swing foot at the new length, and the walk settles on the new
  // gait by step 7.
  double after = 0.0;
  while (m.step() < 8 && !m.fallen()) {
    const long step = m.step();
    const double x = m.support_origin().x();
    m.cycle();
    if (m.step() != step && step == 4) {
      EXPECT_NEAR(m.support_origin().x() - x, slower.step_length, 1e-3);
    }
    if (m.step() == 7) after = std::max(after, max_abs(m.q() - m.reference().q));
  }
  ASSERT_FALSE(m.fallen()) << m.reason();
  // Step 3's swing foot landed at the old length; steps 4 to 7 at the new one.
  const double walked = reference_gait()->gait.step_length + 4 * slower.step_length;
  EXPECT_NEAR(m.support_origin().x(), origin_before + walked, 2e-3);
  EXPECT_LT(after, 1e-5);
}

TEST(Boundaries, AFootThatLandsTiltedIsHeldSoAndTheNextStepsLevelTheWalk) {
  // A push just before touch-down lands the foot pitched: it is held at that pitch (no jump), and
  // the support ankle takes the pitch up so that the following landings are flat again.
  MotionCoordinator m(model(), kGround, reference_gait());
  constexpr double kBeforeTouchDown = 1.45;  // s: 50 ms before the second step lands, at 2 T = 1.5 s
  while (m.time() < kBeforeTouchDown - 1e-9) m.cycle();
  m.push(Vec3(-15.0, 0.0, 0.0), 0.1);  // N backwards, s: a push the walk recovers from
  std::vector<double> pitch;           // of the held foot, at each boundary
  long step = m.step();
  while (m.step() < 6 && !m.fallen()) {
    m.cycle();
    if (m.step() != step) pitch.push_back(m.floor_angles()[1]);
    step = m.step();
  }
  ASSERT_FALSE(m.fallen()) << m.reason();
  ASSERT_EQ(pitch.size(), 5u);          // into steps 2 to 6
  EXPECT_GT(std::abs(pitch[0]), 1e-5);  // rad: the landing right after the push
  EXPECT_LT(std::abs(pitch[3]), 1e-7);  // three steps later
  EXPECT_LT(pose_difference(m.last_boundary().before, m.last_boundary().after), 1e-12);
}

TEST(Boundaries, ResetReturnsToTheStartOfTheCurrentGait) {
  MotionCoordinator m(model(), kGround, reference_gait());
  std::vector<Pose> start, now;
  m.world_poses(start);
  for (int k = 0; k < 2000; ++k) m.cycle();  // 2 s at 1 kHz: into the third step
  m.reset();
  m.world_poses(now);
  EXPECT_EQ(pose_difference(start, now), 0.0);
  EXPECT_EQ(m.time(), 0.0);
  EXPECT_EQ(m.step(), 0);
  EXPECT_EQ(m.support(), Side::right);
}

// ---- the world ----------------------------------------------------------------------------------

TEST(World, FlatGroundMeasuresTheSoles) {
  const FlatGround ground(0.01);
  EXPECT_EQ(ground.ground_height(3.0, -2.0), 0.01);
  const SoleCorners support = {Vec3(0, 0, 0.01), Vec3(1, 0, 0.01), Vec3(1, 1, 0.01), Vec3(0, 1, 0.01)};
  const SoleCorners swing = {Vec3(0, 0, 0.05), Vec3(1, 0, 0.004), Vec3(1, 1, 0.05), Vec3(0, 1, 0.05)};
  const GroundContact c = ground_contact(ground, support, swing);
  EXPECT_NEAR(c.support_height, 0.0, 1e-15);
  EXPECT_NEAR(c.swing_clearance, -0.006, 1e-15);
}

TEST(World, TheSolesOfTheWalkStayOnAndAboveTheGround) {
  MotionCoordinator m(model(), kGround, reference_gait());
  double support = 0.0, lowest = 1.0;
  while (m.step() < 4 && !m.fallen()) {
    m.cycle();
    const GroundContact c = ground_contact(kGround, m.sole_corners(m.support()), m.sole_corners(other(m.support())));
    support = std::max(support, std::abs(c.support_height));
    lowest = std::min(lowest, c.swing_clearance);
  }
  ASSERT_FALSE(m.fallen()) << m.reason();
  EXPECT_LT(support, 1e-9);
  EXPECT_GT(lowest, -1e-6);  // lift-off and touch-down are flat, at 0
}
