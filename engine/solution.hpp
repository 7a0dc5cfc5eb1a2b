#pragma once
// A solved gait (api.md "A solved gait"): samples at constant intervals over one step, and the
// summary of physics.md "Outputs of a solved gait". All positions in the support-foot frame.
#include "gait.hpp"

#include <array>
#include <string>
#include <vector>

namespace bopbop {

/// One value per actuated joint, actuated order (dim kActuated = 8).
using JointValues = std::array<double, kActuated>;
/// The trunk state z = [waist pitch, waist roll, their rates] (rad, rad/s).
using Vec4 = Eigen::Matrix<double, 4, 1>;
/// A 4 x 4 matrix on trunk states, such as the sensitivity d z(T) / d z(0).
using Mat4 = Eigen::Matrix<double, 4, 4>;

/// A solved step's samples at constant intervals, one entry per sample in every vector;
/// positions in the support-foot frame.
struct Samples {
  std::vector<double> t;                        // s, 0 to T inclusive
  std::vector<JointValues> q, qd, qdd;          // rad, rad/s, rad/s^2
  std::vector<JointValues> torque, power;       // N m, W (p_i = P_i q̇_i)
  std::vector<std::array<double, 2>> zmp;       // m, recomputed from the motion (Newton-Euler floor wrench)
  std::vector<std::array<double, 3>> com, pen;  // m
  /// The number of samples.
  std::size_t size() const { return t.size(); }
};

/// The figures of physics.md "Outputs of a solved gait".
struct Summary {
  bool converged = false;
  int iterations = 0;                   // Newton iterations, all phases (multiple shooting, then the paper's eq. 11-14)
  double residual = 0.0;                // max |W [qx; q̇x](0) - [qx; q̇x](T)| (rad, rad/s)
  double mean_power = 0.0;              // W, required: sum_i |P_i q̇_i| over the 8 actuated joints, mean over the step
  double peak_power = 0.0;              // W
  double mean_positive_power = 0.0;     // W, sum_i max(P_i q̇_i, 0): actuators that only spend on positive work
  double mean_signed_power = 0.0;       // W, sum_i P_i q̇_i: about 0 over a periodic step (a check)
  double energy_per_step = 0.0;         // J, the required power integrated over the step
  double energy_per_metre = 0.0;        // J/m, energy_per_step / step_length
  double trunk_pitch_mean = 0.0;        // rad, trunk axis from vertical in the sagittal plane, + forward
  double trunk_pitch_max = 0.0;         // rad, largest |pitch|
  double trunk_roll_max = 0.0;          // rad, largest |roll| (lateral lean)
  double trunk_inclination_mean = 0.0;  // rad, mean angle between the trunk axis and the vertical
  double pen_lateral_excursion = 0.0;   // m, range of the pen's y over the step
  double pen_forward_excursion = 0.0;   // m, range of the pen's x relative to the pelvis' uniform advance
  double zmp_deviation_max = 0.0;       // m, largest distance between the recomputed ZMP and the schedule
  long evaluations = 0;                 // right-hand sides of the trunk system the solve took
  double solve_time = 0.0;              // s, wall time of the solve
};

/// A solved gait: its parameters, its summary, its samples, and what a warm start needs.
struct Solution {
  GaitParameters gait;
  Summary summary;
  Side support = Side::right;         // the solved step; the next one is its mirror image
  Vec4 initial_state = Vec4::Zero();  // [waist pitch, waist roll, their rates] at t = 0
  Mat4 sensitivity = Mat4::Zero();    // d[qx; q̇x](T) / d[qx; q̇x](0), the paper's U, for warm starts
  Samples samples;
};

}  // namespace bopbop
