#pragma once
// Model uncertainty (paper, section 5: a controller must keep the balance "despite external
// disturbances and uncertainties in sensor data and model parameters"): the robot the online
// stage simulates may differ from the model its torques were solved on and its feedback
// computes with, link by link, as a real prototype differs from its CAD model.
#include "errors.hpp"
#include "model.hpp"

#include <string>
#include <vector>

namespace bopbop {

/// How one link of the simulated robot differs from the model's.
struct LinkMismatch {
  std::string link;               // a link with mass (Model::links' name)
  double mass_scale = 1.0;        // its mass times this (no unit)
  double inertia_scale = 1.0;     // its rotational inertia about its mass centre times this (no unit)
  Vec3 com_shift = Vec3::Zero();  // m, its mass centre moved by this, in the link's frame

  static constexpr Range kScale{0.5, 2.0};   // of mass_scale and inertia_scale
  static constexpr Range kShift{-0.1, 0.1};  // m, each component of com_shift
};
/// The links that differ, each named once; empty: the simulated robot is the model.
using ModelMismatch = std::vector<LinkMismatch>;

/// `model` with each named link's mass, inertia and mass centre changed (total mass and the
/// support trees follow); its kinematics, sole and limits stay the model's.
/// @throws ParameterError naming "mismatch[i].link" (no such link, a massless one, or named
///   twice), "mismatch[i].mass_scale" or ".inertia_scale" outside kScale, or
///   "mismatch[i].com_shift" with a component outside kShift (m).
Model mismatched(const Model& model, const ModelMismatch& mismatch);

}  // namespace bopbop
