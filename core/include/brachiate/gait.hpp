#pragma once
// How a swing reaches its next hold (issue 14): with the other hand still holding until the grasp
// (continuous contact), or letting go and flying to it (ricochetal: a flight phase between release
// and grasp). The planner takes Auto: continuous within two reaches, ricochetal beyond them.
#include <string>

namespace brachiate {

enum class Gait { Continuous, Ricochetal, Auto };

const char* gait_name(Gait g);  // "continuous", "ricochetal", "auto"
// The inverse of gait_name; throws InvalidArgument naming the three gaits for anything else.
Gait parse_gait(const std::string& name);

}  // namespace brachiate
