#pragma once
// The robot of models/ (the URDF and the human gait data), loaded once per process: what the
// engine tests, the figure tests and the benchmarks solve and walk. The build sets
// BOPBOP_MODELS_DIR to the source tree's models/.
#include "engine/offline_stage.hpp"

#include <memory>

namespace bopbop::test_support {

inline const Robot& robot() {
  static const Robot r = load_robot(BOPBOP_MODELS_DIR);
  return r;
}

inline const Model& model() { return robot().model; }

/// The paper's reference gait, solved once, sampled at the 1 kHz motion rate (docs/online.md):
/// what the Director walks in the benchmarks.
inline const std::shared_ptr<const Solution>& reference_gait() {
  static const std::shared_ptr<const Solution> gait = [] {
    SolveOptions options;
    options.rate = 1000.0;
    return std::make_shared<const Solution>(solve_gait(robot().model, robot().human, GaitParameters{}, options));
  }();
  return gait;
}

}  // namespace bopbop::test_support
