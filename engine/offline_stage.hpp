#pragma once
// The whole off-line stage: from gait parameters to a solved periodic gait (physics.md).
#include "leg_motion.hpp"
#include "periodic_gait.hpp"
#include "solution.hpp"

namespace bopbop {

// Everything a solve needs that comes from files: the body and the human gait data.
struct Robot {
  Model model;
  HumanGait human;
};
// From models_dir/bopbop.urdf and models_dir/human_gait/ (ModelError, std::runtime_error).
Robot load_robot(const std::string& models_dir);

struct SolveOptions {
  double rate = 250.0;                  // Hz, samples per second of the output
  const Solution* warm_start = nullptr; // a neighbouring solved gait to start Newton from
  ShootingSettings shooting;
  static constexpr Range kRate{10.0, 5000.0};
};

// Validates (ParameterError), solves the periodic gait (InfeasibleGait) and samples it.
Solution solve_gait(const Model& model, const HumanGait& human, const GaitParameters& gait,
                    const SolveOptions& options = {});

// The summary of physics.md "Outputs of a solved gait" from the samples (convergence fields and
// solve time are the caller's).
void summarize(const Samples& samples, const GaitParameters& gait, Summary& summary);

}  // namespace bopbop
