#pragma once
// The whole off-line stage: from gait parameters to a solved periodic gait (physics.md).
#include "body.hpp"
#include "leg_motion.hpp"
#include "periodic_gait.hpp"
#include "solution.hpp"

namespace bopbop {

/// Everything a solve needs that comes from files: the body and the human gait data.
struct Robot {
  Model model;
  HumanGait human;
  std::string urdf;  // the body's URDF text (recordings and Foxglove's /robot_description carry it)
};
/// The body's file in a models folder.
constexpr const char* kBodyFile = "bopbop.urdf";
/// The human gait cycle the leg motion is shaped from, in a models folder (OpenSim subject01, right
/// leg; see its SOURCE.txt).
constexpr const char* kHumanGaitFile = "human_gait/derived_right_leg_cycle_101pts.csv";
/// From models_dir/kBodyFile and models_dir/kHumanGaitFile.
/// @throws ModelError for either file, as load_model() and load_human_gait() say.
Robot load_robot(const std::string& models_dir);
/// The body `body` (body_urdf() of models_dir/kAnthropometryFile) with models_dir/kHumanGaitFile.
/// @throws ParameterError naming the body's field as body_urdf(); ModelError for either file.
Robot make_robot(const std::string& models_dir, const BodyParameters& body);
/// A user's own URDF (load_model()'s checks: BopBop's eight joints, a pen link...) with
/// models_dir/kHumanGaitFile.
/// @throws ModelError naming the file and the link or joint at fault, as load_model().
Robot robot_from_urdf(const std::string& models_dir, const std::string& urdf_path);
/// The same for a URDF's text (an upload), `source` naming it in errors.
Robot robot_from_urdf_text(const std::string& models_dir, std::string urdf, const std::string& source);

/// How solve_gait() samples its result and where it starts.
struct SolveOptions {
  double rate = 250.0;                   // Hz, samples per second of the output
  const Solution* warm_start = nullptr;  // a neighbouring solved gait to start Newton from
  ShootingSettings shooting;
  static constexpr Range kRate{10.0, 5000.0};  // Hz, accepted rates
};

/// Validates, solves the periodic gait and samples it at options.rate, t = 0 to T inclusive.
/// `model` and `human` as load_robot() gives them.
/// @throws ParameterError for a gait validate() refuses, "rate" outside kRate (Hz), or a step the
///   leg motion cannot make on this body (LegMotion: "step_length").
/// @throws ModelError when the body or the human gait cannot give a leg motion (LegMotion).
/// @throws InfeasibleGait when no periodic gait is found, or the trunk leaves its joint limits.
Solution solve_gait(const Model& model, const HumanGait& human, const GaitParameters& gait,
                    const SolveOptions& options = {});

/// The power, energy and pen fields of the summary of physics.md "Outputs of a solved gait", from
/// the samples (at least one); the others (convergence, trunk, ZMP deviation, evaluations, solve
/// time) are the caller's and left as they are. Throws nothing.
void summarize(const Samples& samples, const GaitParameters& gait, Summary& summary);

}  // namespace bopbop
