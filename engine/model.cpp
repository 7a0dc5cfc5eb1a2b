#include "model.hpp"

namespace bopbop {

const std::array<const char*, kActuated> kActuatedNames = {"right_ankle_pitch", "right_knee_pitch", "right_hip_pitch",
                                                           "left_ankle_pitch",  "left_knee_pitch",  "left_hip_pitch",
                                                           "waist_pitch",       "waist_roll"};

}  // namespace bopbop
