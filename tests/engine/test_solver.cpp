// The solved periodic gait, checked against physics that the solver does not use: the ZMP from
// the Newton-Euler floor wrench and from the rates of total momentum, the work-energy balance,
// the periodicity condition, and the documented errors.
#include "engine/kinematics.hpp"
#include "engine/newton_euler.hpp"
#include "engine/offline_stage.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace bopbop;

namespace {

using test_support::robot;

// The reference gait sampled at 2 kHz: samples close enough for the trapezoid work integral and
// the finite-difference momentum rates below to be accurate.
const Solution& reference(double rate = 2000.0) {
  static const Solution s = [rate] {
    SolveOptions o;
    o.rate = rate;
    return solve_gait(robot().model, robot().human, GaitParameters{}, o);
  }();
  return s;
}

// A sample's tree state from the output (actuated order), pseudo-joints still.
void tree_state(const SupportTree& tree, const Samples& s, std::size_t k, VecN& q, VecN& qd, VecN& qdd) {
  q.setZero();
  qd.setZero();
  qdd.setZero();
  for (int j = 0; j < kActuated; ++j) {
    q[tree.dof_of[j]] = s.q[k][j];
    qd[tree.dof_of[j]] = s.qd[k][j];
    qdd[tree.dof_of[j]] = s.qdd[k][j];
  }
}

Vec3 scheduled_zmp(const GaitParameters& g, double t) {
  const ZmpSegment& seg = g.zmp_schedule[static_cast<std::size_t>(zmp_segment_at(g.zmp_schedule, t, g.step_period))];
  return Vec3(seg.x, seg.y, 0.0);
}

// Mechanical energy (kinetic + potential) and momenta from the paper's kinematics.
struct Momenta {
  double energy;
  Vec3 linear, angular;  // angular about the support-frame origin
};
Momenta momenta(const SupportTree& tree, const VecN& q, const VecN& qd) {
  TreeKinematics kin;
  link_frames(tree, q, kin);
  link_inertias(tree, kin);
  link_accelerations(tree, qd, VecN::Zero(), kin);
  // Mass-centre velocities by the chain: v_C = v_Z + w x (C - Z), v_Z from the parent.
  std::array<Vec3, kDof> v_origin;
  Momenta m{0.0, Vec3::Zero(), Vec3::Zero()};
  for (int j = 0; j < kDof; ++j) {
    const int p = tree.body[j].parent;
    const LinkState& s = kin.link[j];
    v_origin[j] = p < 0 ? Vec3::Zero() : Vec3(v_origin[p] + kin.link[p].omega.cross(s.origin - kin.link[p].origin));
    const Vec3 v_c = v_origin[j] + s.omega.cross(s.com - s.origin);
    const double mass = tree.body[j].inertia.mass;
    m.energy += 0.5 * mass * v_c.squaredNorm() + 0.5 * s.omega.dot(s.inertia * s.omega) + mass * kGravity * s.com.z();
    m.linear += mass * v_c;
    m.angular += s.com.cross(mass * v_c) + s.inertia * s.omega;
  }
  return m;
}

}  // namespace

TEST(Solver, ReferenceGaitConvergesToThePeriodicityTolerance) {
  const Solution& s = reference();
  EXPECT_TRUE(s.summary.converged);
  EXPECT_LT(s.summary.residual, ShootingSettings{}.tolerance);
  // Independently: the last sample is the mirror of the first (W of equation 11).
  const Samples& x = s.samples;
  const std::size_t n = x.size() - 1;
  EXPECT_DOUBLE_EQ(x.t[n], GaitParameters{}.step_period);
  EXPECT_NEAR(x.q[n][waist_pitch], x.q[0][waist_pitch], 1e-8);
  EXPECT_NEAR(x.q[n][waist_roll], -x.q[0][waist_roll], 1e-8);
  EXPECT_NEAR(x.qd[n][waist_pitch], x.qd[0][waist_pitch], 1e-8);
  EXPECT_NEAR(x.qd[n][waist_roll], -x.qd[0][waist_roll], 1e-8);
}

TEST(Solver, ZmpFromTheFloorWrenchFollowsTheSchedule) {
  const Solution& s = reference();
  const SupportTree& tree = robot().model.support_tree(s.support);
  NewtonEulerData d;
  VecN q, qd, qdd;
  double worst = 0.0;
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    tree_state(tree, s.samples, k, q, qd, qdd);
    inverse_dynamics(tree, q, qd, qdd, d);
    const Vec2 zmp = zmp_from_floor_wrench(d.floor_wrench);
    worst = std::max(worst, (zmp - scheduled_zmp(s.gait, s.samples.t[k]).head<2>()).norm());
    EXPECT_NEAR(s.samples.zmp[k][0], zmp.x(), 1e-12);
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(Solver, ZmpFromMomentumRatesFollowsTheSchedule) {
  // f = dP/dt + M g e_z and n_0 = dL_0/dt + sum C_i x m_i g e_z (the floor's wrench), with the
  // rates by fourth-order central differences of the momenta over neighbouring samples.
  const Solution& s = reference();
  const SupportTree& tree = robot().model.support_tree(s.support);
  const Samples& x = s.samples;
  std::vector<Momenta> m;
  VecN q, qd, qdd;
  for (std::size_t k = 0; k < x.size(); ++k) {
    tree_state(tree, x, k, q, qd, qdd);
    m.push_back(momenta(tree, q, qd));
  }
  const double dt = x.t[1] - x.t[0];
  const double T = s.gait.step_period;
  double worst = 0.0;
  for (std::size_t k = 2; k + 2 < x.size(); ++k) {
    // The trunk's acceleration jumps at the schedule's breakpoints: skip the samples whose
    // five-point stencil (k - 2 to k + 2) reaches one.
    bool near_jump = false;
    for (const ZmpSegment& seg : s.gait.zmp_schedule) near_jump |= std::abs(x.t[k] - seg.until * T) < 2.5 * dt;
    if (near_jump) continue;
    const auto rate = [&](auto get) {
      return Vec3((get(m[k - 2]) - 8.0 * get(m[k - 1]) + 8.0 * get(m[k + 1]) - get(m[k + 2])) / (12.0 * dt));
    };
    const Vec3 Pdot = rate([](const Momenta& v) { return v.linear; });
    const Vec3 Ldot = rate([](const Momenta& v) { return v.angular; });
    const Vec3 com(x.com[k][0], x.com[k][1], x.com[k][2]);
    const double M = robot().model.mass;
    const Vec3 f = Pdot + Vec3(0, 0, M * kGravity);
    const Vec3 n = Ldot + com.cross(Vec3(0, 0, M * kGravity));
    const Vec2 zmp(-n.y() / f.z(), n.x() / f.z());
    worst = std::max(worst, (zmp - scheduled_zmp(s.gait, x.t[k]).head<2>()).norm());
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(Solver, SignedActuatorWorkEqualsTheChangeInMechanicalEnergy) {
  const Solution& s = reference();
  const SupportTree& tree = robot().model.support_tree(s.support);
  const Samples& x = s.samples;
  VecN q, qd, qdd;
  tree_state(tree, x, 0, q, qd, qdd);
  const double E0 = momenta(tree, q, qd).energy;
  double work = 0.0, scale = 0.0, worst = 0.0;
  for (std::size_t k = 1; k < x.size(); ++k) {
    double p0 = 0, p1 = 0;
    for (int j = 0; j < kActuated; ++j) {
      p0 += x.power[k - 1][j];
      p1 += x.power[k][j];
    }
    // Simpson-free trapezoid at 2 kHz; the power jumps at breakpoints, which are samples.
    work += 0.5 * (x.t[k] - x.t[k - 1]) * (p0 + p1);
    tree_state(tree, x, k, q, qd, qdd);
    const double dE = momenta(tree, q, qd).energy - E0;
    worst = std::max(worst, std::abs(work - dE));
    scale = std::max(scale, std::abs(dE));
  }
  EXPECT_GT(scale, 0.01);  // the energy does change within the step
  EXPECT_LT(worst, 2e-3 * scale) << "largest |W - dE| " << worst << " J over an energy swing of " << scale << " J";
  // Over the whole periodic step the energy returns: the signed sum integrates to about zero.
  EXPECT_LT(std::abs(s.summary.mean_signed_power) * s.gait.step_period, 2e-3 * scale);
}

TEST(Solver, RequiredPowerIsTheSumOfAbsoluteJointPowers) {
  const Solution& s = reference();
  double integral = 0.0;
  for (std::size_t k = 1; k < s.samples.size(); ++k) {
    double a = 0, b = 0;
    for (int j = 0; j < kActuated; ++j) {
      a += std::abs(s.samples.torque[k - 1][j] * s.samples.qd[k - 1][j]);
      b += std::abs(s.samples.torque[k][j] * s.samples.qd[k][j]);
    }
    integral += 0.5 * (s.samples.t[k] - s.samples.t[k - 1]) * (a + b);
  }
  EXPECT_NEAR(s.summary.energy_per_step, integral, 1e-9 * integral);
  EXPECT_NEAR(s.summary.mean_power, integral / s.gait.step_period, 1e-9 * integral);
  EXPECT_NEAR(s.summary.energy_per_metre, integral / s.gait.step_length, 1e-9 * integral);
  EXPECT_GE(s.summary.mean_power, s.summary.mean_positive_power);
  EXPECT_GT(s.summary.mean_positive_power, 0.0);
}

TEST(Solver, SamplesFallOnConstantIntervalsFromZeroToT) {
  SolveOptions o;
  o.rate = 200.0;
  const Solution s = solve_gait(robot().model, robot().human, GaitParameters{}, o);
  ASSERT_EQ(s.samples.size(), 151u);  // 0.75 s at 200 Hz, both ends
  for (std::size_t k = 0; k < s.samples.size(); ++k)
    EXPECT_EQ(s.samples.t[k], 0.0 + static_cast<double>(k) * (1.0 / 200.0));
}

TEST(Solver, TrunkStaysUprightWithinAFewTensOfDegreesOnTheReferenceGait) {
  const Summary& s = reference().summary;
  EXPECT_LT(s.trunk_pitch_max, 40.0 * M_PI / 180.0);
  EXPECT_LT(s.trunk_roll_max, 40.0 * M_PI / 180.0);
}

TEST(Solver, ColdSolveConvergesAcrossTheDocumentedRanges) {
  const Range P = GaitParameters::kPeriod, L = GaitParameters::kLength;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) {
      GaitParameters g;
      g.step_period = P.min + (P.max - P.min) * i / 4.0;
      g.step_length = L.min + (L.max - L.min) * j / 4.0;
      SolveOptions o;
      o.rate = 50.0;  // Hz: coarse samples, since only the convergence is checked
      try {
        const Solution s = solve_gait(robot().model, robot().human, g, o);
        EXPECT_LT(s.summary.residual, 1e-9) << "T " << g.step_period << " L " << g.step_length;
      } catch (const InfeasibleGait& e) {
        ADD_FAILURE() << "T " << g.step_period << " L " << g.step_length << ": " << e.what();
      }
    }
  }
}

TEST(Solver, WarmStartReachesTheSameGaitAsAColdStart) {
  GaitParameters g;
  g.step_length = 0.214;  // m: 1 cm longer than the reference gait, the warm start
  SolveOptions o;
  o.rate = 100.0;  // Hz: coarse samples, since only the initial states and the costs are compared
  const Solution cold = solve_gait(robot().model, robot().human, g, o);
  o.warm_start = &reference();
  const Solution warm = solve_gait(robot().model, robot().human, g, o);
  EXPECT_LT((warm.initial_state - cold.initial_state).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(2 * warm.summary.evaluations, cold.summary.evaluations) << "a warm start should cost far less";
}

TEST(Solver, WarmStartsFromNeighboursAroundAGaitReachItsColdSolution) {
  // Neighbours in every parameter a caller changes (sweeps, sliders, planned gait changes): each
  // warm solve must prove its own convergence and land on the cold solve's gait.
  GaitParameters g;
  g.step_length = 0.25;  // m
  g.step_period = 0.8;   // s
  SolveOptions o;
  o.rate = 50.0;  // Hz: coarse samples, since the initial states and the trunk's samples are compared
  const Solution cold = solve_gait(robot().model, robot().human, g, o);
  std::vector<GaitParameters> neighbours;
  for (double dL : {-0.02, -0.005, 0.005, 0.02}) {
    neighbours.push_back(g);
    neighbours.back().step_length += dL;
  }
  for (double dT : {-0.05, 0.05}) {
    neighbours.push_back(g);
    neighbours.back().step_period += dT;
  }
  neighbours.push_back(g);
  neighbours.back().zmp_schedule[1].x += 0.01;  // m: the single-support segment 1 cm further forward
  for (const GaitParameters& n : neighbours) {
    const Solution from = solve_gait(robot().model, robot().human, n, o);
    o.warm_start = &from;
    const Solution warm = solve_gait(robot().model, robot().human, g, o);
    o.warm_start = nullptr;
    const std::string which = "from T " + std::to_string(n.step_period) + " L " + std::to_string(n.step_length) +
                              " ZMP x " + std::to_string(n.zmp_schedule[1].x);
    EXPECT_LE(warm.summary.residual, 1e-9) << which;
    EXPECT_LT((warm.initial_state - cold.initial_state).cwiseAbs().maxCoeff(), 1e-8) << which;
    ASSERT_EQ(warm.samples.size(), cold.samples.size()) << which;
    for (std::size_t k = 0; k < warm.samples.size(); ++k)
      for (int j : {waist_pitch, waist_roll})
        EXPECT_NEAR(warm.samples.q[k][j], cold.samples.q[k][j], 1e-8) << which << " sample " << k;
  }
}

TEST(Solver, AGaitWithNoSolutionIsRefusedWarmAsCold) {
  // A massless trunk cannot move the ZMP: a neighbour's initial state and sensitivity must not
  // make the warm start report anything but the same refusal.
  Model m = robot().model;
  for (Side side : {Side::right, Side::left})
    for (int dof : {tree_waist_pitch, tree_waist_roll}) m.tree[static_cast<int>(side)].body[dof].inertia = Inertia{};
  SolveOptions o;
  const Solution neighbour = solve_gait(robot().model, robot().human, GaitParameters{}, o);
  o.warm_start = &neighbour;
  try {
    solve_gait(m, robot().human, GaitParameters{}, o);
    FAIL() << "solved warm with a massless trunk";
  } catch (const InfeasibleGait& e) {
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
  }
}

TEST(Solver, OutOfRangeParametersAreRefusedNamingTheField) {
  GaitParameters g;
  g.step_period = 5.0;  // s: GaitParameters::kPeriod ends at 1.2 s
  try {
    solve_gait(robot().model, robot().human, g);
    FAIL() << "accepted a 5 s step";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "step_period");
    EXPECT_NE(std::string(e.what()).find("between"), std::string::npos) << e.what();
  }
  g = GaitParameters{};
  g.zmp_schedule = {{0.5, 0.0, 0.0}, {0.4, 0.0, 0.0}, {1.0, 0.0, 0.0}};
  try {
    solve_gait(robot().model, robot().human, g);
    FAIL() << "accepted decreasing phases";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "zmp_schedule[1].until");
  }
  g.zmp_schedule = {{0.5, 0.0, 0.0}, {1.0, 0.5, 0.0}};  // x = 0.5 m: the sole is 0.152 m long
  try {
    solve_gait(robot().model, robot().human, g);
    FAIL() << "accepted a ZMP off the sole";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "zmp_schedule[1].x");
  }
  g.zmp_schedule = {{0.5, 0.0, 0.0}, {0.9, 0.0, 0.0}};
  EXPECT_THROW(solve_gait(robot().model, robot().human, g), ParameterError);  // does not end at 1
  // Two neighbouring doubles: increasing phases, but one breakpoint once multiplied by T = 0.75 s.
  g.zmp_schedule = {{0.49543508709194095, 0.0, 0.0}, {0.495435087091941, 0.0, 0.0}, {1.0, 0.0, 0.0}};
  try {
    solve_gait(robot().model, robot().human, g);
    FAIL() << "accepted a segment that rounds away to no time";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "zmp_schedule[1].until");
  }
}

TEST(Solver, SingularZmpEquationsAreAnErrorNotANaN) {
  // A trunk without mass cannot move the ZMP: Phi = 0.
  Model m = robot().model;
  for (Side side : {Side::right, Side::left})
    for (int dof : {tree_waist_pitch, tree_waist_roll}) m.tree[static_cast<int>(side)].body[dof].inertia = Inertia{};
  try {
    solve_gait(m, robot().human, GaitParameters{});
    FAIL() << "solved with a massless trunk";
  } catch (const InfeasibleGait& e) {
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
  }
}
