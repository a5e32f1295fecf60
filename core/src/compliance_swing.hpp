#pragma once
// The locked hold of a key-based swing (compliance.cpp): where a compliant hold is at the swing's
// local time t. Internal to the solvers.
#include <brachiate/compliance.hpp>
#include <brachiate/solver.hpp>

namespace brachiate::detail {

struct LockedHold {
  const Compliance* compliance = nullptr;  // null: rigid, never moves
  Vec3 rest{0.0};
  Vec3 down{0.0, 0.0, -1.0};
  double load_mass = 0.0, gravity = 0.0;
  bool preloaded = false;  // hanging from it since before the swing: at its static sag throughout
  HoldState at_grasp;      // grasped at the swing's start in this state, then loaded()
  double x(double t) const;  // displacement along `down` from rest, m
  Vec3 at(double t) const { return rest + x(t) * down; }
  bool moving() const { return compliance != nullptr; }
};

LockedHold locked_hold(const SwingInput& in);

}  // namespace brachiate::detail
