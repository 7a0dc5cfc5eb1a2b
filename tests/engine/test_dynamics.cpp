// The paper's H and h (equations 2 to 7) against an independent recursive Newton-Euler pass,
// and the ZMP equations (9, 10) against the ZMP of the floor's wrench.
#include "engine/dynamics.hpp"
#include "engine/newton_euler.hpp"
#include "engine/urdf.hpp"
#include "engine/zmp.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <random>

using namespace bopbop;

namespace {

using test_support::model;

VecN random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VecN v;
  for (int i = 0; i < kDof; ++i) v[i] = u(rng);
  return v;
}

// H by columns of Newton-Euler without velocity or gravity: H e_k = RNEA(q, 0, e_k).
MatN rnea_mass_matrix(const SupportTree& tree, const VecN& q) {
  NewtonEulerData d;
  MatN H;
  for (int k = 0; k < kDof; ++k) H.col(k) = inverse_dynamics(tree, q, VecN::Zero(), VecN::Unit(k), d, false);
  return H;
}

class BothSupports : public ::testing::TestWithParam<Side> {};

}  // namespace

TEST_P(BothSupports, PaperMassMatrixAndBiasEqualNewtonEuler) {
  const SupportTree& tree = model().support_tree(GetParam());
  std::mt19937 rng(7);
  PaperDynamics paper;
  NewtonEulerData d;
  for (int trial = 0; trial < 50; ++trial) {
    // Random states of walking magnitudes: angles up to 1 rad, rates 3 rad/s, accelerations 10 rad/s^2.
    const VecN q = random_vector(rng, 1.0), qd = random_vector(rng, 3.0), qdd = random_vector(rng, 10.0);
    paper_dynamics(tree, q, qd, paper);
    const MatN H = rnea_mass_matrix(tree, q);
    const VecN h = inverse_dynamics(tree, q, qd, VecN::Zero(), d, true);
    EXPECT_LT((paper.H - H).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
    EXPECT_LT((paper.h - h).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
    const VecN tau = inverse_dynamics(tree, q, qd, qdd, d, true);
    EXPECT_LT((paper.H * qdd + paper.h - tau).cwiseAbs().maxCoeff(), 1e-9) << "equation 1, trial " << trial;
  }
}

TEST_P(BothSupports, MassMatrixSymmetricPositiveDefiniteOnActuatedJoints) {
  const SupportTree& tree = model().support_tree(GetParam());
  std::mt19937 rng(11);
  PaperDynamics paper;
  for (int trial = 0; trial < 50; ++trial) {
    paper_dynamics(tree, random_vector(rng, 1.2), random_vector(rng, 2.0), paper);
    EXPECT_LT((paper.H - paper.H.transpose()).cwiseAbs().maxCoeff(), 1e-10);
    Eigen::Matrix<double, kActuated, kActuated> Ha;
    for (int i = 0; i < kActuated; ++i)
      for (int j = 0; j < kActuated; ++j) Ha(i, j) = paper.H(tree.dof_of[i], tree.dof_of[j]);
    const Eigen::SelfAdjointEigenSolver<decltype(Ha)> eig(Ha);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6) << "trial " << trial;
  }
}

TEST_P(BothSupports, ZmpEquationsAreTheFloorMomentAboutTheZmp) {
  // With the pseudo-joints still, Phi q̈x + phi must equal minus the floor's horizontal moment
  // about p^ZMP, computed from the Newton-Euler floor wrench: n_p = n_0 - p x f.
  const SupportTree& tree = model().support_tree(GetParam());
  std::mt19937 rng(3);
  TreeKinematics kin;
  ZmpEquations eq;
  NewtonEulerData d;
  for (int trial = 0; trial < 50; ++trial) {
    VecN q = random_vector(rng, 0.6), qd = random_vector(rng, 2.0), qdd = random_vector(rng, 8.0);
    for (int k : {floor_roll, floor_pitch}) q[k] = qd[k] = qdd[k] = 0.0;
    // A ZMP on the sole (0.152 m by 0.055 m about its centre): x = -0.04, 0 or 0.04 m, y = 0 or 0.01 m.
    const Vec3 p(0.04 * (trial % 3 - 1), 0.01 * (trial % 2), 0.0);
    VecN qdd0 = qdd;
    for (int x : kCompensating) qdd0[x] = 0.0;
    link_frames(tree, q, kin);
    link_accelerations(tree, qd, qdd0, kin);
    zmp_equations(tree, kin, p, eq);
    const Vec2 qddx(qdd[kCompensating[0]], qdd[kCompensating[1]]);
    inverse_dynamics(tree, q, qd, qdd, d, true);
    const Vec3 n_p = d.floor_wrench.head<3>() - p.cross(Vec3(d.floor_wrench.tail<3>()));
    EXPECT_LT((eq.Phi * qddx + eq.phi + n_p.head<2>()).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;

    // Solving equation 10 puts the ZMP of the resulting motion exactly at p.
    const Vec2 solved = -eq.Phi.inverse() * eq.phi;
    for (int j = 0; j < 2; ++j) qdd[kCompensating[j]] = solved[j];
    inverse_dynamics(tree, q, qd, qdd, d, true);
    EXPECT_LT((zmp_from_floor_wrench(d.floor_wrench) - p.head<2>()).norm(), 1e-10) << "trial " << trial;
  }
}

TEST_P(BothSupports, StandingStillHasItsZmpUnderItsCentreOfMass) {
  const SupportTree& tree = model().support_tree(GetParam());
  std::mt19937 rng(5);
  TreeKinematics kin;
  NewtonEulerData d;
  for (int trial = 0; trial < 20; ++trial) {
    VecN q = trial == 0 ? VecN::Zero() : random_vector(rng, 0.4);
    q[floor_roll] = q[floor_pitch] = 0.0;
    inverse_dynamics(tree, q, VecN::Zero(), VecN::Zero(), d, true);
    link_frames(tree, q, kin);
    Vec3 com = Vec3::Zero();
    double mass = 0.0;
    for (int j = 0; j < kDof; ++j) {
      com += tree.body[j].inertia.mass * kin.link[j].com;
      mass += tree.body[j].inertia.mass;
    }
    com /= mass;
    EXPECT_NEAR(mass, model().mass, 1e-12);
    EXPECT_LT((zmp_from_floor_wrench(d.floor_wrench) - com.head<2>()).norm(), 1e-12) << "trial " << trial;
    EXPECT_NEAR(d.floor_wrench[5], mass * kGravity, 1e-9);  // the floor carries the weight
  }
}

INSTANTIATE_TEST_SUITE_P(Support, BothSupports, ::testing::Values(Side::right, Side::left),
                         [](const auto& p) { return std::string(side_name(p.param)); });
