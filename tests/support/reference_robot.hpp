#pragma once
// The robot of models/ (the URDF and the human gait data), loaded once per process: what the
// engine tests, the figure tests and the benchmarks solve and walk. The build sets
// BOPBOP_MODELS_DIR to the source tree's models/.
#include "engine/offline_stage.hpp"

namespace bopbop::test_support {

inline const Robot& robot() {
  static const Robot r = load_robot(BOPBOP_MODELS_DIR);
  return r;
}

inline const Model& model() { return robot().model; }

}  // namespace bopbop::test_support
