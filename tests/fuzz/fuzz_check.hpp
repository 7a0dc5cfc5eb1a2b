#pragma once
// What the fuzz targets share: a property that must hold, and the shipped robot.
#include "reference_robot.hpp"

#include <cstdio>
#include <cstdlib>

namespace bopbop::fuzz {

// A broken property ends the run with a crash, so that libFuzzer (or the replay driver) keeps
// and names the input.
inline void require(bool holds, const char* property) {
  if (holds) return;
  std::fprintf(stderr, "fuzz: broken property: %s\n", property);
  std::abort();
}

// models/bopbop.urdf and the human gait data, loaded once (the engine tests' loader).
using test_support::robot;

}  // namespace bopbop::fuzz
