#pragma once
// The forward dynamics of the online stage (paper section 2, the second possibility after
// equation 1: "knowing the torques P and the system state q and q̇, the accelerations q̈ can be
// determined"): H q̈ = P - h on the support-rooted tree with the support foot held, i.e. the two
// foot-floor pseudo-joints locked (q̈ = 0 there) and the 8 x 8 actuated block solved.
//
// H and h come from composite bodies in the support-foot frame: the same equation 7 as
// dynamics.hpp, summed once per subtree instead of once per pair of joints, so one evaluation is
// O(n) plus the 8 x 8 Cholesky factorisation. Spatial vectors here are Plücker coordinates at the
// support-frame origin: motions [w; v_O], forces [n_O; f] (moment about the origin; force). A
// subtree's spatial inertia is kept as its mass M, first moment c = sum m C and rotational
// inertia about the origin K = sum (J + m (|C|^2 1 - C C^T)): I [w; v] = [K w + c x v; M v - c x w].
#include "kinematics.hpp"
#include "newton_euler.hpp"

namespace bopbop {

/// One value per actuated joint, in the actuated order (dim kActuated = 8).
using VecA = Eigen::Matrix<double, kActuated, 1>;
/// kActuated x kActuated, rows and columns in the actuated order.
using MatA = Eigen::Matrix<double, kActuated, kActuated>;

/// A force on the mass centre of one body of the tree (a push on the trunk): N, support-foot frame.
struct ExternalForce {
  int body = -1;              // tree body, -1 for none
  Vec3 force = Vec3::Zero();  // N, support-foot frame
};

/// Everything one evaluation writes (no allocation: fixed sizes only). Support-foot frame;
/// wrenches [n_O (N m); f (N)] about its origin.
struct ForwardDynamicsData {
  TreeKinematics kin;           // stages 1 to 3 at (q, q̇, q̈ = 0)
  std::array<Vec6, kDof> axis;  // s_j = [e_j; Z_j x e_j], the joint's unit motion
  /// A subtree's spatial inertia, about the support-frame origin.
  struct Composite {
    double mass = 0.0;           // kg
    Vec3 moment = Vec3::Zero();  // first moment of mass about the origin (kg m)
    Mat3 K = Mat3::Zero();       // rotational inertia about the origin (kg m^2)
  };
  std::array<Composite, kDof> composite;  // the subtree of body j
  std::array<Vec6, kDof> bias;            // wrench the subtree of j needs at q̈ = 0: gravity and
                                          //   velocity terms, less the push
  std::array<Vec6, kDof> column;          // composite_j s_j: the subtree's wrench per unit q̈_j (actuated j)
  VecN h;                                 // N m, equation 7's h (with the push: h - J^T f), all 10 rows
  MatA H_aa;                              // kg m^2, equation 7's H, actuated block (actuated order): the
                                          //   pseudo-joints are held, their columns never used
  MatA L;                                 // its Cholesky factor, H_aa = L L^T (lower triangle)
  VecA inverse_diagonal;                  // 1 / L_ii
  Vec6 floor_wrench;                      // what the floor exerts on the robot, [n_O; f]
};

/// The actuated block of a tree vector: entry j is v[tree.dof_of[j]] (actuated order).
/// \param[in] v A tree vector (dim kDof, tree order), in any unit. Throws nothing.
VecA actuated(const SupportTree& tree, const VecN& v);

/// The part of an evaluation that does not depend on P: frames, H, h and the Cholesky factor of the
/// actuated block H_aa, at q and q̇ over the whole tree (pseudo-joints at their locked angles,
/// rates 0) with the push.
/// \param[in] q, qd Tree angles and rates (dim kDof, tree order; rad, rad/s).
/// Returns false when H_aa is not positive definite (a non-finite state); throws nothing.
bool held_foot_dynamics(const SupportTree& tree, const VecN& q, const VecN& qd, const ExternalForce& push,
                        ForwardDynamicsData& d);

/// Then q̈ (dim kDof, tree order, rad/s^2; 0 on the pseudo-joints) from H_aa q̈_a = P - h_a, P
/// the actuated torques (N m, actuated order), after held_foot_dynamics() returned true on `d`.
/// Returns false when q̈ is not finite; throws nothing.
bool held_foot_accelerations(const SupportTree& tree, const VecA& P, const ForwardDynamicsData& d, VecN& qdd);

/// What the floor exerts on the robot at that q̈ (dim kDof, tree order, rad/s^2): the whole
/// robot's need, [n_O (N m); f (N)] in the support-foot frame = bias_root + sum_j column_j q̈_j
/// (what the pseudo-joints' rows of equation 1 hold, in full). Throws nothing.
Vec6 floor_wrench(const ForwardDynamicsData& d, const VecN& qdd);

/// The wrench of `push` about the support frame's origin, [C x f; f] (N m, N), C the pushed body's
/// mass centre in `d`'s state; zero for no push.
Vec6 external_wrench(const ForwardDynamicsData& d, const ExternalForce& push);
/// Its generalised forces, J^T [C x f; f] (N m, actuated order): s_k . w for each actuated joint k
/// that carries the pushed body; zero for no push. With held_foot_dynamics for no push, this is how
/// a push the controller does not model enters the plant: H_aa q̈ = P - h + J^T w.
VecA generalised_force(const SupportTree& tree, const ForwardDynamicsData& d, const ExternalForce& push);

/// All three (d.floor_wrench filled): q̈ (dim kDof, tree order, rad/s^2) from the actuated
/// torques P (N m) at (q, q̇). Returns false as the first two do; throws nothing.
bool forward_dynamics(const SupportTree& tree, const VecN& q, const VecN& qd, const VecA& P, const ExternalForce& push,
                      VecN& qdd, ForwardDynamicsData& d);

}  // namespace bopbop
